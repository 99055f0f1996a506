#include "common/trajectory.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <utility>

#include "common/atomic_file.h"
#include "common/error.h"

namespace brhpo {
namespace {

using Json = nlohmann::json;

Json VectorToJson(const Eigen::VectorXf& v) {
  Json out = Json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw Error(Location{path_, 0, 0, field}, message);
  }

  const Json& Get(const Json& object, const std::string& key, const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) Fail(where + key, "missing");
    return *it;
  }

  Eigen::VectorXf Vector(const Json& j, int dim, const std::string& field) const {
    if (!j.is_array()) Fail(field, "expected an array of numbers");
    if (dim >= 0 && static_cast<int>(j.size()) != dim) {
      Fail(field, "expected " + std::to_string(dim) + " numbers, got " + std::to_string(j.size()));
    }
    Eigen::VectorXf v(static_cast<int>(j.size()));
    for (size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_number()) Fail(field, "expected a number at index " + std::to_string(i));
      v[static_cast<int>(i)] = j[i].get<float>();
    }
    return v;
  }

  template <typename T>
  T Number(const Json& object, const std::string& key, const std::string& where) const {
    const Json& j = Get(object, key, where);
    if (!j.is_number()) Fail(where + key, "expected a number");
    return j.get<T>();
  }

  bool Bool(const Json& object, const std::string& key) const {
    const Json& j = Get(object, key, "");
    if (!j.is_boolean()) Fail(key, "expected true or false");
    return j.get<bool>();
  }

 private:
  std::string path_;
};

}  // namespace

void WriteTrajectory(const Trajectory& t, const std::string& path) {
  Json j;
  j["format"] = "brhpo-trajectory";
  j["version"] = 1;
  j["task"] = t.task;
  j["algo"] = t.algo;
  j["train_step"] = t.train_step;
  j["episode"] = t.episode;
  j["goal_dim"] = t.goal_dim;
  j["desired_goal"] = VectorToJson(t.desired_goal);
  j["success"] = t.success;
  j["success_final"] = t.success_final;
  j["final_distance"] = t.final_distance;
  j["return"] = t.episode_return;
  Json achieved = Json::array();
  for (const auto& a : t.achieved) achieved.push_back(VectorToJson(a));
  j["achieved"] = std::move(achieved);
  Json subtasks = Json::array();
  for (const auto& s : t.subtasks) {
    subtasks.push_back({{"start", s.start_step},
                        {"end", s.end_step},
                        {"subgoal", VectorToJson(s.subgoal)},
                        {"reachability", s.reachability}});
  }
  j["subtasks"] = std::move(subtasks);
  if (!t.visual_names.empty()) {
    j["visual_names"] = t.visual_names;
    j["poses"] = t.poses;
  }
  WriteFileAtomically(path, j.dump() + "\n");
}

Trajectory ReadTrajectory(const std::string& path) {
  const std::string text = ReadWholeFile(path);
  Reader r(path);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    r.Fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "brhpo-trajectory") {
    r.Fail("format", "not a brhpo trajectory file");
  }
  if (r.Number<int>(j, "version", "") != 1) r.Fail("version", "unsupported version");
  Trajectory t;
  t.task = r.Get(j, "task", "").get<std::string>();
  t.algo = j.value("algo", "");
  t.train_step = r.Number<int64_t>(j, "train_step", "");
  t.episode = r.Number<int>(j, "episode", "");
  t.goal_dim = r.Number<int>(j, "goal_dim", "");
  if (t.goal_dim < 1 || t.goal_dim > 16) r.Fail("goal_dim", "must be between 1 and 16");
  t.desired_goal = r.Vector(r.Get(j, "desired_goal", ""), t.goal_dim, "desired_goal");
  t.success = r.Bool(j, "success");
  t.success_final = r.Bool(j, "success_final");
  t.final_distance = r.Number<float>(j, "final_distance", "");
  t.episode_return = r.Number<float>(j, "return", "");
  const Json& achieved = r.Get(j, "achieved", "");
  if (!achieved.is_array() || achieved.empty()) r.Fail("achieved", "expected a non-empty array");
  for (size_t i = 0; i < achieved.size(); ++i) {
    t.achieved.push_back(r.Vector(achieved[i], t.goal_dim, "achieved[" + std::to_string(i) + "]"));
  }
  const Json& subtasks = r.Get(j, "subtasks", "");
  if (!subtasks.is_array()) r.Fail("subtasks", "expected an array");
  const int steps = static_cast<int>(t.achieved.size());
  for (size_t i = 0; i < subtasks.size(); ++i) {
    const std::string where = "subtasks[" + std::to_string(i) + "].";
    SubtaskRecord s;
    s.start_step = r.Number<int>(subtasks[i], "start", where);
    s.end_step = r.Number<int>(subtasks[i], "end", where);
    if (s.start_step < 0 || s.end_step < s.start_step || s.end_step >= steps) {
      r.Fail(where + "end", "step range outside the trajectory");
    }
    s.subgoal = r.Vector(r.Get(subtasks[i], "subgoal", where), t.goal_dim, where + "subgoal");
    s.reachability = r.Number<float>(subtasks[i], "reachability", where);
    t.subtasks.push_back(std::move(s));
  }
  if (j.contains("visual_names")) {
    t.visual_names = j["visual_names"].get<std::vector<std::string>>();
    t.poses = r.Get(j, "poses", "").get<std::vector<std::vector<float>>>();
    for (size_t i = 0; i < t.poses.size(); ++i) {
      if (t.poses[i].size() != 7 * t.visual_names.size()) {
        r.Fail("poses[" + std::to_string(i) + "]", "expected 7 numbers per visual");
      }
    }
  }
  return t;
}

void TruncateTrajectory(int last, Trajectory* t) {
  if (last <= 0 || static_cast<int>(t->achieved.size()) <= last + 1) return;
  t->achieved.resize(static_cast<size_t>(last) + 1);
  if (t->poses.size() > t->achieved.size()) t->poses.resize(t->achieved.size());
  std::vector<SubtaskRecord> kept;
  for (SubtaskRecord s : t->subtasks) {
    if (s.start_step > last) continue;
    s.end_step = std::min(s.end_step, last);
    kept.push_back(std::move(s));
  }
  t->subtasks = std::move(kept);
}

int FirstSuccessStep(const Trajectory& t, double radius) {
  if (t.desired_goal.size() != t.goal_dim) return -1;
  for (size_t i = 0; i < t.achieved.size(); ++i) {
    if (t.achieved[i].size() == t.goal_dim && (t.achieved[i] - t.desired_goal).norm() <= radius) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace brhpo
