# OpenCV's ml::EM trains the mixtures (gmm_train.cpp only); it stays out of the public headers.
find_package(OpenCV REQUIRED COMPONENTS core ml)
facet_add_module(classify DEPS facet::core facet::search facet::io PRIVATE_DEPS opencv_core opencv_ml nanoflann::nanoflann)
target_include_directories(facet_classify SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
