// The translation unit that builds the GoogleTest programs' shared precompiled header
// (sv_use_test_pch in cmake/sv_helpers.cmake); it holds no code of its own.
