sv_add_library(vision
  SOURCES landmark_detector.cc shape_pipeline.cc histogram_kmeans.cc haar_features.cc
          cascade_boost.cc cascade_xml.cc cascade.cc cascade_detect.cc floor_scan.cc
  PUBLIC_DEPS sonarvision::core opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs opencv_objdetect nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(sonarvision_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
sv_add_test(vision landmark_detector DEPS sonarvision::sim opencv_imgproc)
sv_add_test(vision shape_pipeline DEPS opencv_imgproc)
sv_add_test(vision cascade DEPS opencv_imgproc opencv_objdetect COST 46)
sv_add_test(vision floor_scan DEPS sonarvision::nav opencv_imgproc)
sv_add_test(vision cascade_detect DEPS opencv_imgproc opencv_objdetect)
