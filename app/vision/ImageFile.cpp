// Implementation of image file input/output (ImageFile.h) with OpenCV's codecs.
#include "vision/ImageFile.h"

#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace saccade::vision {

core::Result<core::Frame> loadFrame(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) return core::makeError(core::ErrorCode::BadInput, path + ": cannot open image file");
  }
  cv::Mat bgr;
  try {
    bgr = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    bgr.release();
  }
  if (bgr.empty()) return core::makeError(core::ErrorCode::BadInput, path + ": not a readable image");
  cv::Mat rgba;
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  core::Frame f;
  f.width = rgba.cols;
  f.height = rgba.rows;
  f.rgba.assign(rgba.data, rgba.data + rgba.total() * 4);
  return f;
}

namespace {
core::Status writeMat(const std::string& path, const cv::Mat& bgrOrGray) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgrOrGray);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) return core::makeError(core::ErrorCode::BadInput, path + ": cannot write image (unknown extension or unwritable)");
  return {};
}
}  // namespace

core::Status saveFrame(const std::string& path, const core::Frame& frame) {
  cv::Mat rgba(frame.height, frame.width, CV_8UC4, const_cast<uint8_t*>(frame.rgba.data()));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  return writeMat(path, bgr);
}

core::Status saveFloatImage(const std::string& path, const std::vector<float>& pixels, int width, int height,
                            int channels) {
  cv::Mat f(height, width, channels == 4 ? CV_32FC4 : CV_32FC1, const_cast<float*>(pixels.data()));
  cv::Mat u8;
  f.convertTo(u8, channels == 4 ? CV_8UC4 : CV_8UC1, 255.0);
  if (channels == 4) cv::cvtColor(u8, u8, cv::COLOR_RGBA2BGR);
  return writeMat(path, u8);
}

}  // namespace saccade::vision
