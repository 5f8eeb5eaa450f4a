cmake_minimum_required(VERSION 3.21)
project(aegsbfn_consumer LANGUAGES CXX)
find_package(aegsbfn CONFIG REQUIRED)
include(${CMAKE_CURRENT_SOURCE_DIR}/../extract_readme_example.cmake)
aegsbfn_extract_readme_example(${AEGSBFN_README} ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
add_executable(aegsbfn_consumer ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
target_link_libraries(aegsbfn_consumer PRIVATE aegsbfn::aegsbfn)
# Stricter than the library's own flags: aegsbfn's headers must reach the
# consumer as system headers (today they hold -Wsign-conversion findings in
# network/detail/shifted_exp.hpp, so without SYSTEM this build fails).
target_compile_options(aegsbfn_consumer PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion
                       -Wshadow -Werror)
