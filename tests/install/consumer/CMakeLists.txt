# A separate project built on the installed sonarvision package (docs/install.md): configure
# it with -DCMAKE_PREFIX_PATH=PREFIX.
cmake_minimum_required(VERSION 3.25)
project(sonarvision_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(sonarvision REQUIRED)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE sonarvision::fusion sonarvision::sim)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(consumer PRIVATE SV_PACKAGE_VERSION="${sonarvision_VERSION}")
