# A braking team's consumer of focusdepth, built against the installed interface package, not the source tree:
#   cmake -S examples/braking_consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/usr   (or the install prefix)
#   cmake --build /tmp/consumer && /tmp/consumer/braking_consumer --profile /usr/share/focusdepth/dds/local.xml
cmake_minimum_required(VERSION 3.25)
project(braking_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# focusdepth::interface: the IDL's types and the topic table; focusdepth::brake: the obstacle rule, here applied
# to each map as a cross-check of brake_monitor's decision. Fast DDS and OpenCV come in through the package.
find_package(focusdepth 0.2 CONFIG REQUIRED)

add_executable(braking_consumer main.cpp topic_qos.cpp)
target_compile_options(braking_consumer PRIVATE -Wall -Wextra)
target_link_libraries(braking_consumer PRIVATE focusdepth::interface focusdepth::brake)
