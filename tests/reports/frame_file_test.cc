// Frame files (study/store/frame_file.h): what is written is read back, the XDMF beside it
// describes every frame with the right sizes, and the renders draw from a frame.
#include "study/store/frame_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "reports/plots/specimen_render.h"
#include "study/store/result_store.h"

namespace interlock {
namespace {

Frame TwoBondedSpheres(int label) {
  Frame f;
  f.time = 0.1 * label;
  f.label = label;
  f.points = {0.01, 0.02, 0.03, 0.012, 0.02, 0.03, 0.05, 0.05, 0.05};
  f.radius = {0.001, 0.001, 0.02};
  f.velocity = {0, 0, -1, 0, 0, -1, 0, 0, 0};
  f.kind = {1, 1, 0};
  f.clump = {-1, -1, -1};
  f.group = {2, 2, 1};
  f.bonds = {0, 1};
  f.bond_normal_force = {12.5 * label};
  f.bond_shear_force = {0.5};
  f.bond_twist_moment = {0.0};
  f.bond_bending_moment = {0.01};
  f.bond_broken = {0};
  f.upper[0] = f.upper[1] = f.upper[2] = 0.1;
  return f;
}

TEST(FrameFile, RoundTripAndXdmf) {
  const std::string stem = (std::filesystem::temp_directory_path() / "interlock-frames-test").string();
  {
    FrameFile file(stem);
    file.Append(TwoBondedSpheres(0));
    file.Append(TwoBondedSpheres(4));
  }
  const std::vector<Frame> frames = ReadFrames(stem + ".h5");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].label, 4);
  EXPECT_DOUBLE_EQ(frames[1].time, 0.4);
  EXPECT_EQ(frames[1].points, TwoBondedSpheres(4).points);
  EXPECT_EQ(frames[1].bonds, (std::vector<std::int64_t>{0, 1}));
  EXPECT_DOUBLE_EQ(frames[1].bond_normal_force[0], 50.0);
  EXPECT_DOUBLE_EQ(frames[0].upper[2], 0.1);
  std::ifstream in(stem + ".xdmf");
  std::stringstream xdmf;
  xdmf << in.rdbuf();
  const std::string x = xdmf.str();
  EXPECT_NE(x.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(x.find("TopologyType=\"Polyline\" NumberOfElements=\"1\" NodesPerElement=\"2\""), std::string::npos);
  EXPECT_NE(x.find("interlock-frames-test.h5:/frame_0001/points"), std::string::npos);
  EXPECT_NE(x.find("<Time Value=\"4\"/>"), std::string::npos);
  // Renders from the frame.
  const std::string png = stem + "-section.png", grid = stem + "-geogrid.png";
  plots::RenderCrossSectionPng(frames[1], "test", png);
  EXPECT_TRUE(plots::RenderGeogridPng(frames[1], "test", grid));
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  EXPECT_GT(std::filesystem::file_size(grid), 1000u);
  for (const std::string& p : {stem + ".h5", stem + ".xdmf", png, grid}) std::filesystem::remove(p);
}

TEST(FrameFile, RefusesAFileThatIsNotAFrameFile) {
  const std::string path = (std::filesystem::temp_directory_path() / "interlock-not-frames.h5").string();
  {
    std::ofstream out(path);
    out << "not hdf5";
  }
  EXPECT_THROW(ReadFrames(path), StoreError);
  std::filesystem::remove(path);
}

// The renders' scale bar: a round length a fifth of the view or less (the demo's 0.24 m box
// gets 20 mm, the thesis's 1.8 m box 200 mm), never below 10 mm.
TEST(SpecimenRender, ScaleBarIsARoundLengthAFifthOfTheViewOrLess) {
  EXPECT_DOUBLE_EQ(plots::ScaleBarLength(0.24), 0.02);
  EXPECT_DOUBLE_EQ(plots::ScaleBarLength(0.25), 0.05);
  EXPECT_DOUBLE_EQ(plots::ScaleBarLength(1.8), 0.2);
  EXPECT_DOUBLE_EQ(plots::ScaleBarLength(0.02), 0.01);
  EXPECT_DOUBLE_EQ(plots::ScaleBarLength(100.0), 0.5);
}

}  // namespace
}  // namespace interlock
