// Offscreen rendering makes a real image: its size, not blank, different for two poses,
// and the platform's colour where the camera must see the platform.
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "render/offscreen_renderer.h"
#include "render/png_image.h"
#include "sim/master_binding.h"
#include "sim/mujoco_model.h"
#include "src/math/rotation.h"
#include "tests/mujoco_fixture.h"

namespace spmtwin::sim {
namespace {

const std::string kModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";

using render::OffscreenRenderer;
using render::ReadPng;
using render::RgbImage;
using render::WritePng;

class Rendering : public testing::MujocoTest {
 protected:
  static void SetUpTestSuite() {
    model_ = LoadModelFile(kModel).release();
    renderer_ = new OffscreenRenderer(model_, 640, 480);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    mj_deleteModel(model_);
  }
  RgbImage RenderPose(const Eigen::Matrix3d& R_0E, const std::string& camera, mjData* data) {
    const MasterBinding binding(model_);
    EXPECT_TRUE(binding.SetPose(model_, data, kin::MasterGeometry::Default(), R_0E));
    return renderer_->Render(data, camera, {});
  }
  // Pixel (column, row from the top) where the camera sees the world point `p`.
  static Eigen::Vector2d Project(const mjData* data, int camera, const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(data->cam_xpos + 3 * camera);
    const Eigen::Matrix3d R =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->cam_xmat + 9 * camera);
    const Eigen::Vector3d local = R.transpose() * (p - c);  // camera looks along -z, y up
    const double focal = 240.0 / std::tan(0.5 * model_->cam_fovy[camera] * M_PI / 180.0);
    return {320.0 + focal * local.x() / -local.z(), 240.0 - focal * local.y() / -local.z()};
  }

  static mjModel* model_;
  static OffscreenRenderer* renderer_;
};
mjModel* Rendering::model_ = nullptr;
OffscreenRenderer* Rendering::renderer_ = nullptr;

double Variance(const RgbImage& image) {
  double sum = 0.0, sum_squares = 0.0;
  for (std::uint8_t v : image.pixels) {
    sum += v;
    sum_squares += static_cast<double>(v) * v;
  }
  const double n = static_cast<double>(image.pixels.size());
  return sum_squares / n - (sum / n) * (sum / n);
}

TEST_F(Rendering, ARealImageOfTheRightSize) {
  DataPtr data(mj_makeData(model_));
  const RgbImage image = RenderPose(Eigen::Matrix3d::Identity(), "oblique", data.get());
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);
  ASSERT_EQ(image.pixels.size(), 640u * 480u * 3u);
  EXPECT_GT(Variance(image), 200.0);  // not blank, not a flat colour
  // Written and read back as PNG.
  const std::string path =
      ::testing::TempDir() + "/spmtwin_render_" + std::to_string(getpid()) + ".png";
  WritePng(image, path);
  const RgbImage back = ReadPng(path);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.pixels, image.pixels);
  std::filesystem::remove(path);
}

TEST_F(Rendering, TwoPosesGiveTwoImages) {
  DataPtr data(mj_makeData(model_));
  const RgbImage home = RenderPose(Eigen::Matrix3d::Identity(), "front", data.get());
  const RgbImage tilted =
      RenderPose(kin::RotationFromTiltTorsion(0.3, 0.5, 0.6), "front", data.get());
  long differing = 0;
  for (std::size_t i = 0; i < home.pixels.size(); i += 3) {
    differing += std::abs(home.pixels[i] - tilted.pixels[i]) +
                     std::abs(home.pixels[i + 1] - tilted.pixels[i + 1]) >
                 40;
  }
  EXPECT_GT(differing, 2000) << "pixels that changed between the two poses";
}

TEST_F(Rendering, ThePlatformIsWhereTheCameraMustSeeIt) {
  DataPtr data(mj_makeData(model_));
  for (const char* camera : {"oblique", "top", "front", "side"}) {
    const RgbImage image = RenderPose(Eigen::Matrix3d::Identity(), camera, data.get());
    const int id = RequireId(model_, mjOBJ_CAMERA, camera);
    // The top of the platform hub, beside the handle's foot (orange, 0.95 0.55 0.10).
    const MasterBinding binding(model_);
    const Eigen::Vector3d point = binding.cor() + Eigen::Vector3d(0.02, -0.012, 0.006);
    const Eigen::Vector2d pixel = Project(data.get(), id, point);
    ASSERT_TRUE(pixel.x() > 0 && pixel.x() < 640 && pixel.y() > 0 && pixel.y() < 480) << camera;
    const std::uint8_t* rgb = image.At(static_cast<int>(pixel.x()), static_cast<int>(pixel.y()));
    EXPECT_GT(rgb[0], 120) << camera << ": " << int(rgb[0]) << " " << int(rgb[1]) << " "
                           << int(rgb[2]);
    EXPECT_GT(rgb[0], rgb[1] + 25)
        << camera << ": " << int(rgb[0]) << " " << int(rgb[1]) << " " << int(rgb[2]);
    EXPECT_GT(rgb[1], rgb[2] + 25) << camera;
  }
}

// Each quality level draws a whole image of the size asked, written as a PNG that reads back
// the same; the levels differ where they should.
TEST_F(Rendering, EveryQualityGivesAValidPngOfTheSizeAsked) {
  DataPtr data(mj_makeData(model_));
  const MasterBinding binding(model_);
  ASSERT_TRUE(binding.SetPose(model_, data.get(), kin::MasterGeometry::Default(),
                              kin::RotationFromTiltTorsion(0.3, 0.5, 0.6)));
  std::vector<RgbImage> images;
  for (const auto quality : {render::RenderQuality::kDraft, render::RenderQuality::kNormal,
                             render::RenderQuality::kHigh}) {
    const render::RenderSettings settings = render::SettingsFor(quality, /*video=*/false);
    OffscreenRenderer renderer(model_, 320, 240, settings);
    const RgbImage image = renderer.Render(data.get(), "oblique", {});
    ASSERT_EQ(image.width, 320);
    ASSERT_EQ(image.height, 240);
    ASSERT_EQ(image.pixels.size(), 320u * 240u * 3u);
    EXPECT_GT(Variance(image), 200.0) << render::ToString(quality);
    const std::string path = ::testing::TempDir() + "/spmtwin_quality_" +
                             render::ToString(quality) + std::to_string(getpid()) + ".png";
    WritePng(image, path, settings.png_compression, settings.png_all_filters);
    const RgbImage back = ReadPng(path);
    std::filesystem::remove(path);
    EXPECT_EQ(back.width, 320);
    EXPECT_EQ(back.height, 240);
    EXPECT_EQ(back.pixels, image.pixels) << render::ToString(quality);
    images.push_back(image);
  }
  EXPECT_NE(images[0].pixels, images[1].pixels);  // facets and antialiased edges
  EXPECT_NE(images[1].pixels, images[2].pixels);  // shadows and 8x multisampling
}

TEST_F(Rendering, UnknownCameraAndOversizedImageAreRefused) {
  DataPtr data(mj_makeData(model_));
  mj_forward(model_, data.get());
  EXPECT_THROW(renderer_->Render(data.get(), "fisheye", {}), std::runtime_error);
  EXPECT_THROW(OffscreenRenderer(model_, 4000, 3000), std::runtime_error);
}

}  // namespace
}  // namespace spmtwin::sim
