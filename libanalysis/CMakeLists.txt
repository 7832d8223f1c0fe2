add_library(analysis export/frame_table.cpp)
target_link_libraries(analysis PUBLIC dem)
