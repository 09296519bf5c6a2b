# A user's CMake project: docs/example.c through find_package(teanoise), run by install_test.sh
# against a staged install (CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.13)
project(teanoise_example C)
find_package(teanoise 0.2 REQUIRED)
add_executable(example "${EXAMPLE_SRC}")
set_property(TARGET example PROPERTY C_STANDARD 99)
target_link_libraries(example PRIVATE teanoise::teanoise)
