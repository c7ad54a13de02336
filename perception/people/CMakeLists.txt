# hestia::perception people: learning and recognising known people (issue #8).
# Detection (OpenCV cascades from Debian's opencv-data, HOG people), aligned
# crops, features (uniform LBP histograms, or an ONNX model through OpenCV
# DNN) and the C1/C2 classifiers. No dependency on the knowledge base.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect dnn)
add_library(hestia_perception_people src/detect.cpp src/image_size.cpp src/features.cpp src/resnet.cpp src/recognizer.cpp)
add_library(hestia::perception_people ALIAS hestia_perception_people)
target_include_directories(hestia_perception_people PUBLIC include)
target_include_directories(hestia_perception_people SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(hestia_perception_people
  PUBLIC opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE opencv_objdetect opencv_dnn nlohmann_json::nlohmann_json hestia_warnings)
