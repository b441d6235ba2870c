# Monitoring clients (docs/monitoring.md): they subscribe to the frames the
# orchestrator publishes and never talk back to the run.
add_library(cosim_client STATIC frame_subscriber.cpp command_line.cpp web_state.cpp)
target_include_directories(cosim_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosim_client PUBLIC cosim_proto cosim_common cppzmq)

# The library of the same name is the publisher; the program keeps the name
# users type.
add_executable(cosim_monitor_program monitor_main.cpp)
set_target_properties(cosim_monitor_program PROPERTIES OUTPUT_NAME cosim_monitor)
target_link_libraries(cosim_monitor_program PRIVATE cosim_client)

add_executable(cosim_record record_main.cpp)
target_link_libraries(cosim_record PRIVATE cosim_client)

# The web page is embedded in the server at configure time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html COSIM_WEB_PAGE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html)
configure_file(web/web_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/web_page.cpp @ONLY)
add_executable(cosim_web web_main.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_page.cpp)
target_include_directories(cosim_web PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/web)
target_link_libraries(cosim_web PRIVATE cosim_client PkgConfig::CPP_HTTPLIB Threads::Threads)

# The Python client's wire module, generated into the build folder (never
# committed): cosim.Monitor (client/python/cosim/monitor.py) finds it there.
set(COSIM_PYTHON_PROTO_DIR ${CMAKE_CURRENT_BINARY_DIR}/python)
add_custom_command(
  OUTPUT ${COSIM_PYTHON_PROTO_DIR}/cosim_pb2.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${COSIM_PYTHON_PROTO_DIR}
  COMMAND protobuf::protoc --python_out=${COSIM_PYTHON_PROTO_DIR}
          -I ${PROJECT_SOURCE_DIR}/proto ${PROJECT_SOURCE_DIR}/proto/cosim.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/cosim.proto
  COMMENT "Generating the Python wire module for client/python")
add_custom_target(cosim_python_proto ALL DEPENDS ${COSIM_PYTHON_PROTO_DIR}/cosim_pb2.py)
