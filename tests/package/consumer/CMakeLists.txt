# A program outside the project, built against an installed odibr.
cmake_minimum_required(VERSION 3.22)
project(odibr_consumer LANGUAGES CXX)

find_package(odibr 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_17)
target_compile_options(consumer PRIVATE -Wall -Wextra)
target_link_libraries(consumer PRIVATE odibr::odibr)
