# A minimal outside project using an installed libclog (the template for your own).
cmake_minimum_required(VERSION 3.25)
project(clog_consumer LANGUAGES CXX)

find_package(clog 0.1 REQUIRED COMPONENTS core io)

add_executable(clog_consumer main.cpp)
target_link_libraries(clog_consumer PRIVATE clog::clog)
