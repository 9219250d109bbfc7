# SPDX-License-Identifier: MIT
# A program outside the wardtone tree that uses the installed package, as a
# user's project would: run_consumer_test.sh builds it with
# CMAKE_PREFIX_PATH set to a temporary install prefix.
cmake_minimum_required(VERSION 3.22)
project(wardtone_consumer LANGUAGES CXX)

find_package(wardtone 1 REQUIRED)

add_executable(wardtone_consumer main.cpp)
target_link_libraries(wardtone_consumer PRIVATE wardtone::wardtone)
