# Fuzzing the wire-protocol decoders (docs/protocol.md): the host's C++ decoder
# (fuzz_decoder.cpp) and the reference firmware's C decoder and device state machine, compared
# with the C++ one (fuzz_c_decoder.cpp, devices/firmware).
#  - In the main build: each fuzz entry point is linked with a replay main and runs the corpus as
#    the ctests `devices_fuzz_corpus_replay` and `devices_fuzz_c_decoder_agrees_with_the_cpp_decoder_on_the_corpus`; with
#    -DCMGLAB_FUZZ=ON and clang as the compiler the real libFuzzer targets `devices_fuzz_decoder`
#    and `devices_fuzz_c_decoder` are built as well.
#  - Standalone (tests/fuzz/run.sh): `cmake -S tests/fuzz -DCMAKE_CXX_COMPILER=clang++
#    -DCMAKE_C_COMPILER=clang` builds only the libFuzzer targets, with
#    -fsanitize=fuzzer,address,undefined (the C sources too).
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED PROJECT_NAME)
  project(cmglab_fuzz LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  get_filename_component(CMGLAB_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  set(CMGLAB_FUZZ ON)
  set(cmglab_fuzz_standalone ON)
else()
  set(CMGLAB_ROOT ${PROJECT_SOURCE_DIR})
  option(CMGLAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
  set(cmglab_fuzz_standalone OFF)
endif()

find_package(nlohmann_json 3.10 REQUIRED)  # wire_schema.cpp includes core/common/errors.h only
set(fuzz_protocol_sources
  ${CMGLAB_ROOT}/devices/protocol/crc32c.cpp
  ${CMGLAB_ROOT}/devices/protocol/cobs.cpp
  ${CMGLAB_ROOT}/devices/protocol/frame.cpp
  ${CMGLAB_ROOT}/devices/protocol/frame_decoder.cpp
  ${CMGLAB_ROOT}/devices/protocol/messages.cpp
  ${CMGLAB_ROOT}/devices/protocol/wire_schema.cpp
  ${CMGLAB_ROOT}/devices/protocol/rig_schemas.cpp)
# The reference firmware's C sources, compiled here (with the fuzzer's instrumentation when
# fuzzing) rather than linked from devices/firmware.
set(fuzz_firmware_sources
  ${CMGLAB_ROOT}/devices/firmware/cmgfw_crc32c.c
  ${CMGLAB_ROOT}/devices/firmware/cmgfw_cobs.c
  ${CMGLAB_ROOT}/devices/firmware/cmgfw_frame.c
  ${CMGLAB_ROOT}/devices/firmware/cmgfw_schema.c
  ${CMGLAB_ROOT}/devices/firmware/cmgfw_watchdog.c
  ${CMGLAB_ROOT}/devices/firmware/cmgfw_link.c)

if(CMGLAB_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(devices_fuzz_decoder fuzz_decoder.cpp ${fuzz_protocol_sources})
  target_include_directories(devices_fuzz_decoder PRIVATE ${CMGLAB_ROOT})
  target_link_libraries(devices_fuzz_decoder PRIVATE nlohmann_json::nlohmann_json)
  target_compile_options(devices_fuzz_decoder PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined)
  target_link_options(devices_fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined)

  add_executable(devices_fuzz_c_decoder fuzz_c_decoder.cpp ${fuzz_protocol_sources}
                 ${fuzz_firmware_sources})
  target_include_directories(devices_fuzz_c_decoder PRIVATE ${CMGLAB_ROOT} ${CMGLAB_ROOT}/devices/firmware)
  target_link_libraries(devices_fuzz_c_decoder PRIVATE nlohmann_json::nlohmann_json)
  target_compile_options(devices_fuzz_c_decoder PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined)
  target_link_options(devices_fuzz_c_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
elseif(cmglab_fuzz_standalone)
  message(FATAL_ERROR "the fuzz build needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()

if(NOT cmglab_fuzz_standalone)
  add_executable(devices_fuzz_replay fuzz_decoder.cpp replay_main.cpp ${fuzz_protocol_sources})
  target_include_directories(devices_fuzz_replay PRIVATE ${CMGLAB_ROOT})
  target_link_libraries(devices_fuzz_replay PRIVATE nlohmann_json::nlohmann_json)
  add_test(NAME devices_fuzz_corpus_replay
           COMMAND devices_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
  set_tests_properties(devices_fuzz_corpus_replay PROPERTIES LABELS unit TIMEOUT 120)

  add_executable(devices_fuzz_c_replay fuzz_c_decoder.cpp replay_main.cpp ${fuzz_protocol_sources}
                 ${fuzz_firmware_sources})
  target_include_directories(devices_fuzz_c_replay PRIVATE ${CMGLAB_ROOT} ${CMGLAB_ROOT}/devices/firmware)
  target_link_libraries(devices_fuzz_c_replay PRIVATE nlohmann_json::nlohmann_json)
  add_test(NAME devices_fuzz_c_decoder_agrees_with_the_cpp_decoder_on_the_corpus
           COMMAND devices_fuzz_c_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
  set_tests_properties(devices_fuzz_c_decoder_agrees_with_the_cpp_decoder_on_the_corpus PROPERTIES LABELS unit TIMEOUT 120)
endif()
