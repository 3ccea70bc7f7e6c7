# A downstream project of an installed ejtune: only find_package and the installed headers
# (tests/install/package.sh builds it against an empty prefix after `cmake --install`), with the
# compiler's default language: the target must bring C++20 along.
cmake_minimum_required(VERSION 3.22)
project(ejtune_downstream LANGUAGES CXX)
# No CMAKE_CXX_STANDARD here, as a user would write it: ejtune::ejtune carries C++20 itself.

find_package(ejtune 0.1 CONFIG REQUIRED)

add_executable(alpha_bracket main.cpp)
target_link_libraries(alpha_bracket PRIVATE ejtune::ejtune)
