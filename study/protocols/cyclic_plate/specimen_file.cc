#include "study/protocols/cyclic_plate/specimen_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <thread>
#include <vector>

#include "study/store/hdf5_util.h"
#include "study/store/result_store.h"

namespace interlock::cyclic {
namespace {

constexpr const char* kFormat = "interlock-specimen-1";

// The engine writes and reads snapshots by path; the bytes go through a private temporary file,
// private to the thread too: a study's --jobs may prepare the same specimen (one gradation and
// seed under two loading options) on two threads of one process at once.
std::string TemporaryName(const std::string& path, const char* what) {
  return path + "." + what + "." + std::to_string(::getpid()) + "-" +
         std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())) + ".tmp";
}

}  // namespace

void SaveSpecimenFile(const std::string& path, const World& world, const nlohmann::json& record) {
  const std::string snap = TemporaryName(path, "snap");
  world.SaveSnapshot(snap);
  std::vector<std::uint8_t> bytes;
  {
    std::ifstream in(snap, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::filesystem::remove(snap);

  const std::string temporary = TemporaryName(path, "h5");
  {
    Hid file(Check(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                   "create specimen file '" + temporary + "'"),
             H5Fclose);
    WriteAttribute(file.get(), "format", std::string(kFormat));
    WriteScalarString(file.get(), "record", record.dump());
    WriteDataset(file.get(), "engine_snapshot", bytes);
    Hid bodies = CreateGroup(file.get(), "bodies");
    const Bodies& b = world.bodies();
    std::vector<double> x, y, z, radius;
    std::vector<std::int64_t> groups, id;
    for (std::size_t i = 0; i < b.size(); ++i) {
      x.push_back(b.position[i].x);
      y.push_back(b.position[i].y);
      z.push_back(b.position[i].z);
      radius.push_back(b.radius[i]);
      groups.push_back(b.groups[i]);
      id.push_back(b.id[i]);
    }
    WriteDataset(bodies.get(), "x", x);
    WriteDataset(bodies.get(), "y", y);
    WriteDataset(bodies.get(), "z", z);
    WriteDataset(bodies.get(), "radius", radius);
    WriteDataset(bodies.get(), "groups", groups);
    WriteDataset(bodies.get(), "id", id);
    bodies.Close("close /bodies");
    file.Close("close specimen file '" + temporary + "'");
  }
  std::filesystem::rename(temporary, path);
}

bool LoadSpecimenFile(const std::string& path, World* world, nlohmann::json* record) {
  if (!std::filesystem::exists(path)) return false;
  std::vector<std::uint8_t> bytes;
  {
    Hid file(Check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                   "open specimen file '" + path + "'"),
             H5Fclose);
    if (!AttributeExists(file.get(), "format") ||
        ReadStringAttribute(file.get(), "format") != kFormat) {
      throw StoreError("'" + path + "' is not an Interlock specimen file (" + kFormat + ")");
    }
    *record = nlohmann::json::parse(ReadScalarString(file.get(), "record"));
    bytes = ReadBytes(file.get(), "engine_snapshot");
  }
  const std::string snap = TemporaryName(path, "snap");
  {
    std::ofstream out(snap, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    *world = World::LoadSnapshot(snap);
  } catch (...) {
    std::filesystem::remove(snap);
    throw;
  }
  std::filesystem::remove(snap);
  return true;
}

}  // namespace interlock::cyclic
