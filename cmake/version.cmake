# The project's version is the first released heading of CHANGELOG.md ("## [X.Y.Z] - date";
# an "## [Unreleased]" heading above it is skipped).

# sv_changelog_version(<out-var> <changelog>)
function(sv_changelog_version out changelog)
  file(STRINGS ${changelog} headings REGEX "^## \\[[0-9]+\\.[0-9]+\\.[0-9]+\\]")
  if(NOT headings)
    message(FATAL_ERROR "${changelog}: no '## [X.Y.Z]' heading to take the version from")
  endif()
  list(GET headings 0 first)
  string(REGEX REPLACE "^## \\[([0-9]+\\.[0-9]+\\.[0-9]+)\\].*" "\\1" version "${first}")
  set(${out} ${version} PARENT_SCOPE)
  # A new heading re-runs the configure step.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${changelog})
endfunction()
