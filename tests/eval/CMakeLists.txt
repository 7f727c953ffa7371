# pointing-eval (build/bin): offline evaluations printing a table and, last, one JSON object.
add_library(pointing_eval_step STATIC step_metrics.cpp step_eval.cpp)
target_link_libraries(pointing_eval_step PUBLIC pointing_options pointing_control pointing_servo_models)

add_executable(pointing-eval main.cpp)
target_link_libraries(pointing-eval PRIVATE pointing_options pointing_eval_step nlohmann_json::nlohmann_json)

# The fusion evaluation belongs to the estimate engineer; compile it in only once it has landed.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fusion_eval.cpp AND TARGET pointing_estimate AND TARGET pointing_sensor_models)
  target_sources(pointing-eval PRIVATE fusion_eval.cpp)
  target_link_libraries(pointing-eval PRIVATE pointing_estimate pointing_sensor_models)
  target_compile_definitions(pointing-eval PRIVATE POINTING_EVAL_HAVE_FUSION=1)
endif()
