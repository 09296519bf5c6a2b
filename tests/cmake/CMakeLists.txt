# A user's CMake project: docs/example.c through find_package(teanoise), and with RENDER_SRC
# (examples/render_frame.c) a program of the render library through teanoise::render; run by
# install_test.sh against a staged install (CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.13)
project(teanoise_example C)
find_package(teanoise 0.2 REQUIRED)
add_executable(example "${EXAMPLE_SRC}")
set_property(TARGET example PROPERTY C_STANDARD 99)
target_link_libraries(example PRIVATE teanoise::teanoise)
if(RENDER_SRC)
  if(NOT TARGET teanoise::render)
    message(FATAL_ERROR "find_package(teanoise) gave no teanoise::render")
  endif()
  add_executable(render_frame "${RENDER_SRC}")
  set_property(TARGET render_frame PROPERTY C_STANDARD 99)
  target_link_libraries(render_frame PRIVATE teanoise::render)
endif()
