// Helpers of the recording tests: the hand-written MJCF fixture, scratch folders, and a pinhole
// model of the overview camera written independently of the library's camera code.
#pragma once

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sage::testing_util {

struct ModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct DataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

inline std::string FixturePath(const std::string& name) {
  return std::string(SAGE_SOURCE_DIR) + "/tests/recording/fixtures/" + name;
}

inline ModelPtr LoadModel(const std::string& path) {
  char error[1000] = "";
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (model == nullptr) throw std::runtime_error(path + ": " + error);
  return model;
}

inline ModelPtr LoadFixture() { return LoadModel(FixturePath("three_robots.xml")); }

inline DataPtr MakeForwardData(const mjModel* model) {
  DataPtr data(mj_makeData(model));
  mj_forward(model, data.get());
  return data;
}

// An empty folder of its own for one test.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("sage_recording_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Pixel (column, row from the top) where a world point appears under a free camera looking
// straight down with azimuth 90 (image right = +x, up = +y): a pinhole at height
// lookat.z + distance, focal length (height / 2) / tan(fovy / 2).
inline Eigen::Vector2d ProjectTopDown(const mjvCamera& camera, double fovy_deg, int width,
                                      int height, const Eigen::Vector3d& point) {
  const double focal = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  const double depth = camera.lookat[2] + camera.distance - point.z();
  return {0.5 * width + focal * (point.x() - camera.lookat[0]) / depth,
          0.5 * height - focal * (point.y() - camera.lookat[1]) / depth};
}

// Mean rgb (0..1) of the (2 half + 1)^2 pixels around (column, row) of a top-down rgb24 image.
inline Eigen::Vector3d MeanColour(const std::vector<unsigned char>& rgb, int width, int height,
                                  double column, double row, int half = 2) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  const int c0 = static_cast<int>(std::lround(column)), r0 = static_cast<int>(std::lround(row));
  for (int r = r0 - half; r <= r0 + half; ++r) {
    for (int c = c0 - half; c <= c0 + half; ++c) {
      if (r < 0 || r >= height || c < 0 || c >= width) continue;
      const size_t at = 3 * (static_cast<size_t>(r) * width + c);
      sum += Eigen::Vector3d(rgb[at], rgb[at + 1], rgb[at + 2]) / 255.0;
      ++count;
    }
  }
  return count > 0 ? Eigen::Vector3d(sum / count) : Eigen::Vector3d::Zero();
}

// Cosine between two colours: 1 for the same hue and saturation at any brightness.
inline double ColourCosine(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.dot(b) / (a.norm() * b.norm() + 1e-12);
}

inline Eigen::Vector3d Rgb(const std::array<float, 4>& rgba) { return {rgba[0], rgba[1], rgba[2]}; }

inline double PixelVariance(const std::vector<unsigned char>& rgb) {
  double sum = 0.0, sum2 = 0.0;
  for (unsigned char v : rgb) sum += v, sum2 += double(v) * v;
  const double n = static_cast<double>(rgb.size());
  return sum2 / n - (sum / n) * (sum / n);
}

}  // namespace sage::testing_util

namespace sage::testing_util {

// Writes the MJCF text to a scratch file and loads it.
inline ModelPtr LoadModelFromText(const std::string& xml, const std::string& name) {
  const std::filesystem::path path = ScratchDir("mjcf_" + name) / (name + ".xml");
  {
    std::FILE* file = std::fopen(path.c_str(), "w");
    if (file == nullptr) throw std::runtime_error("cannot write " + path.string());
    std::fputs(xml.c_str(), file);
    std::fclose(file);
  }
  ModelPtr model = LoadModel(path.string());
  std::filesystem::remove_all(path.parent_path());
  return model;
}

}  // namespace sage::testing_util
