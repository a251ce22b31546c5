// .vtu/.vtp/.pvd series round trip and the ffmpeg video pipe.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "render/demo_scene.hpp"
#include "render/frame_writer.hpp"
#include "render/video_pipe.hpp"
#include "render/vtu_series.hpp"

namespace propice {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(VtuSeries, RoundTripsParticlesPosesAndLoads) {
  const fs::path dir = freshDir("propice_vtu_series_test");
  DemoScene demo = makeDemoScene(2000, 0.2);
  Snapshot a = demo.snapshot;
  a.loadHistory.resize(5);
  Snapshot b = a;
  b.step += 10;
  b.time_s += 1e-3;
  b.damage[3] = 0.5f;
  b.bodyPoses[0].rotation = Eigen::AngleAxisd(0.7, Vec3::UnitX()).toRotationMatrix();
  b.bodyPoses[0].translation = Vec3(0.01, 0, 0);
  for (int i = 0; i < 3; ++i) b.loadHistory.push_back(demoLoadSample(b.time_s + 1e-4 * i));
  b.loadHistory.back().bodies[0].perGroup.resize(4);
  b.loadHistory.back().bodies[0].perGroup[2].force = Vec3(1, 2, 3);

  VtuSeriesWriter writer(dir.string(), "ice", {demo.propeller});
  writer.write(a);
  writer.write(b);
  ASSERT_TRUE(fs::exists(writer.pvdPath()));
  EXPECT_TRUE(fs::exists(dir / "ice_000001.vtu"));
  EXPECT_TRUE(fs::exists(dir / "ice_body0_000001.vtp"));

  VtuSeriesReader reader(writer.pvdPath());
  ASSERT_EQ(reader.size(), 2u);
  EXPECT_DOUBLE_EQ(reader.time(1), b.time_s);
  const Snapshot rb = reader.read(1);
  EXPECT_EQ(rb.step, b.step);
  EXPECT_DOUBLE_EQ(rb.time_s, b.time_s);
  ASSERT_EQ(rb.positions.size(), b.positions.size());
  EXPECT_EQ(rb.positions, b.positions);
  EXPECT_EQ(rb.damage, b.damage);
  EXPECT_EQ(rb.speed, b.speed);
  EXPECT_EQ(rb.detached, b.detached);
  ASSERT_EQ(rb.loadHistory.size(), b.loadHistory.size());
  for (std::size_t i = 0; i < b.loadHistory.size(); ++i) {
    EXPECT_DOUBLE_EQ(rb.loadHistory[i].time_s, b.loadHistory[i].time_s);
    EXPECT_TRUE(
        rb.loadHistory[i].bodies[0].total.force.isApprox(b.loadHistory[i].bodies[0].total.force));
  }
  ASSERT_EQ(rb.loadHistory.back().bodies[0].perGroup.size(), 4u);
  EXPECT_EQ(rb.loadHistory.back().bodies[0].perGroup[2].force, Vec3(1, 2, 3));
  ASSERT_EQ(rb.bodyPoses.size(), 1u);
  EXPECT_TRUE(rb.bodyPoses[0].rotation.isApprox(b.bodyPoses[0].rotation));
  EXPECT_TRUE(rb.bodyPoses[0].translation.isApprox(b.bodyPoses[0].translation));
  // Going back re-reads the history: frame 0 holds only its own samples.
  EXPECT_EQ(reader.read(0).loadHistory.size(), a.loadHistory.size());

  const auto meshes = reader.bodies();
  ASSERT_EQ(meshes.size(), 1u);
  ASSERT_EQ(meshes[0].vertices.size(), demo.propeller.vertices.size());
  for (std::size_t i = 0; i < meshes[0].vertices.size(); ++i)
    ASSERT_LT((meshes[0].vertices[i] - demo.propeller.vertices[i]).norm(), 1e-12);
  EXPECT_EQ(meshes[0].quads, demo.propeller.quads);
  EXPECT_EQ(meshes[0].group, demo.propeller.group);
  EXPECT_EQ(meshes[0].groupNames, demo.propeller.groupNames);
}

TEST(VtuSeries, MissingOrWrongFilesAreInputErrors) {
  EXPECT_THROW(VtuSeriesReader("/nonexistent/series.pvd"), std::exception);
  const fs::path dir = freshDir("propice_vtu_bad_test");
  std::ofstream(dir / "bad.pvd") << "<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"/>";
  EXPECT_THROW(VtuSeriesReader((dir / "bad.pvd").string()), std::exception);
}

TEST(VideoPipe, WritesAnMp4WhenFfmpegIsThere) {
  const ToolCheck ffmpeg = checkFfmpeg();
  if (!ffmpeg.available) {
    EXPECT_NE(ffmpeg.message.find("apt-get install ffmpeg"), std::string::npos);
    GTEST_SKIP() << ffmpeg.message;
  }
  const fs::path dir = freshDir("propice_video_test");
  const std::string path = (dir / "clip.mp4").string();
  Image frame;
  frame.width = 65;  // odd on purpose: the pipe pads to even for yuv420p
  frame.height = 49;
  frame.rgb.resize(static_cast<std::size_t>(frame.width * frame.height * 3));
  {
    VideoPipe video;
    video.open(path, frame.width, frame.height, 10);
    for (int f = 0; f < 10; ++f) {
      for (std::size_t i = 0; i < frame.rgb.size(); ++i)
        frame.rgb[i] = static_cast<std::uint8_t>((i + 7 * f) % 251);
      video.write(frame);
    }
    EXPECT_EQ(video.framesWritten(), 10);
    Image wrong = frame;
    wrong.width = 64;
    EXPECT_THROW(video.write(wrong), std::invalid_argument);
    video.close();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_GT(fs::file_size(path), 1000u);
}

}  // namespace
}  // namespace propice
