find_package(CLI11 REQUIRED GLOBAL)
# The `motionwave` command: argument parsing and printing over workflow/. CLI11 stays inside these .cpp files.
add_library(mw_cli STATIC
  app.cpp
  context.cpp
  examples.cpp
  output_file.cpp
  progress.cpp
  import_command.cpp
  catalogue_commands.cpp
  export_command.cpp
  export_original.cpp
  maintenance_commands.cpp
  archive_commands.cpp
  verify_command.cpp
  solve_command.cpp
  export_archive.cpp
  segment_command.cpp
  segment_evaluate_command.cpp
  index_commands.cpp
  query_commands.cpp
  compose_commands.cpp
  laban_commands.cpp
  body_commands.cpp
  view_command.cpp
  performance_commands.cpp
)
target_include_directories(mw_cli PUBLIC ${MW_INCLUDE_ROOT})
target_link_libraries(mw_cli PUBLIC mw_workflow mw_markers mw_db mw_segment mw_index mw_motion mw_compose mw_body mw_view PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(motionwave main.cpp)
target_link_libraries(motionwave PRIVATE mw_cli)
install(TARGETS motionwave RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
