target_sources(hps_engine PRIVATE
    scenario_error.cpp toml_section.cpp scenario_file.cpp event_reader.cpp scenario_json.cpp number_format.cpp csv_writer.cpp
    trajectory_csv.cpp result_files.cpp surrogate_files.cpp expression_parser.cpp toml_string_position.cpp
    equation_model_file.cpp fault_point.cpp folder_lock.cpp published_folder.cpp text_file.cpp netcdf_file.cpp
    # Internal: they include toml++, which an installed program must not need.
    toml_section.hpp toml_string_position.hpp equation_model_file.hpp event_reader.hpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    scenario_error.hpp scenario_file.hpp scenario_json.hpp number_format.hpp csv_writer.hpp
    trajectory_csv.hpp result_files.hpp surrogate_files.hpp expression_parser.hpp fault_point.hpp folder_lock.hpp
    published_folder.hpp text_file.hpp netcdf_file.hpp)
# NetCDF-4 (Debian's libnetcdf-dev, C API): the library's own business, like toml++.
target_include_directories(hps_engine SYSTEM PRIVATE ${HPS_NETCDF_INCLUDE_DIR})
target_link_libraries(hps_engine PRIVATE ${HPS_NETCDF_LIBRARY})
