find_package(Ceres REQUIRED)
# OpenCV (features2d) finds the amplitude-image keypoints of the feature odometry
# (feature_matching.cpp only); it stays out of the public headers.
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d)
facet_add_module(registration DEPS facet::core facet::search PRIVATE_DEPS Ceres::ceres ${OpenCV_LIBS})
target_include_directories(facet_registration SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
