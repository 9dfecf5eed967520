// Ground truth files (FORMATS.md section 4), validated on reading.
#include "topopose/io/truth_io.h"

#include "json_util.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace topopose::io {

nlohmann::json truthToJson(const Truth& truth) {
  nlohmann::json parts = nlohmann::json::object();
  for (const auto& [name, p] : truth.parts) parts[name] = {p.x(), p.y(), p.z()};
  return {{"frame", truth.frame}, {"parts", parts}};
}

Truth truthFromJson(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& key, const std::string& what) {
    return InputError(source + ": key \"" + key + "\": " + what);
  };
  if (!j.is_object()) throw InputError(source + ": expected a JSON object {\"frame\", \"parts\"}");
  Truth t;
  if (!j.contains("frame")) throw fail("frame", "missing (expected the frame number)");
  const auto& f = j["frame"];
  if (!f.is_number_integer() || f.get<long long>() < 0 || f.get<long long>() > 1000000000)
    throw fail("frame", "expected an integer >= 0, got " + f.dump());
  t.frame = f.get<int>();
  if (!j.contains("parts")) throw fail("parts", "missing (expected {\"name\": [x, y, z], ...})");
  const auto& parts = j["parts"];
  if (!parts.is_object()) throw fail("parts", "expected an object {\"name\": [x, y, z], ...}");
  for (auto it = parts.begin(); it != parts.end(); ++it) {
    const std::string key = "parts." + it.key();
    if (it.key().empty()) throw fail(key, "empty part name");
    const auto& v = it.value();
    if (!v.is_array() || v.size() != 3)
      throw fail(key, "expected a position [x, y, z], got " + v.dump());
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) {
      const auto& c = v[static_cast<std::size_t>(i)];
      if (!c.is_number() || !std::isfinite(c.get<double>()))
        throw fail(key, "expected three finite numbers, got " + v.dump());
      p[i] = c.get<double>();
    }
    t.parts[it.key()] = p;
  }
  return t;
}

Truth readTruth(const std::string& path) {
  return truthFromJson(detail::parseJson<nlohmann::json>(readTextFile(path, kMaxJsonFileBytes), path),
                       path);
}

void writeTruth(const Truth& truth, const std::string& path) {
  writeFileAtomic(path, truthToJson(truth).dump(2) + "\n");
}

std::string truthPath(const std::string& dir, int frame) {
  return (fs::path(dir) / (std::to_string(frame) + ".json")).string();
}

std::map<int, Truth> readTruthDir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir + ": truth folder not found (expected <frame>.json files)");
  std::map<int, Truth> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".json") continue;
    const std::string stem = entry.path().stem().string();
    if (stem.empty() || stem.size() > 9 ||
        stem.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const int frame = std::stoi(stem);
    Truth t = readTruth(entry.path().string());
    if (t.frame != frame)
      throw InputError(entry.path().string() + ": key \"frame\": " + std::to_string(t.frame) +
                       " differs from the file name (frame " + std::to_string(frame) + ")");
    out[frame] = std::move(t);
  }
  return out;
}

}  // namespace topopose::io
