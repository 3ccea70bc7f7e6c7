# A downstream project of an installed ejtune: only find_package and the installed headers
# (tests/install/package.sh builds it against an empty prefix after `cmake --install`).
cmake_minimum_required(VERSION 3.22)
project(ejtune_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ejtune 0.1 CONFIG REQUIRED)

add_executable(alpha_bracket main.cpp)
target_link_libraries(alpha_bracket PRIVATE ejtune::ejtune)
