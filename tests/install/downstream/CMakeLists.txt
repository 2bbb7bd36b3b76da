# A downstream project embedding nusselt from an installed tree (see ../run_install_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(nusselt_downstream LANGUAGES CXX)

find_package(nusselt CONFIG REQUIRED)

add_executable(downstream main.cc)
target_link_libraries(downstream PRIVATE nusselt::robust nusselt::scene)
