#include "dexmpc/task/task.h"

#include <filesystem>

#include "dexmpc/core/error.h"
#include "dexmpc/core/state.h"
#include "dexmpc/task/custom_fields.h"

namespace dexmpc {

std::string ResolveBeside(const std::string& file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

Task LoadTask(const std::string& path, SphereCylinderCollider collider) {
  Task task;
  task.path = path;
  task.model = LoadModel(path, collider);
  task.platform = Platform(task.model.get(), path);
  task.cost = Cost::FromModel(task.model.get(), path);
  const auto world = FindText(task.model.get(), "task:world");
  task.world_path = world ? ResolveBeside(path, *world) : path;
  if (world && !std::filesystem::exists(task.world_path)) {
    throw InputError(path, "<text name=\"task:world\">", "the world model '" + task.world_path + "' does not exist");
  }
  if (const auto key = FindText(task.model.get(), "task:keyframe")) {
    if (mj_name2id(task.model.get(), mjOBJ_KEY, key->c_str()) < 0) {
      throw InputError(path, "<text name=\"task:keyframe\">", "keyframe '" + *key + "' is not in the model");
    }
    task.keyframe = *key;
  }
  if (const auto calibration = FindText(task.model.get(), "task:calibration")) {
    task.calibration_path = ResolveBeside(path, *calibration);
    if (!std::filesystem::exists(task.calibration_path)) {
      throw InputError(path, "<text name=\"task:calibration\">",
                       "the calibration file '" + task.calibration_path + "' does not exist");
    }
  }
  return task;
}

void Task::InitialState(double* x) const {
  const mjModel* m = model.get();
  DataPtr d = MakeData(m);
  int key = keyframe.empty() ? (m->nkey > 0 ? 0 : -1) : mj_name2id(m, mjOBJ_KEY, keyframe.c_str());
  if (key >= 0) {
    mj_resetDataKeyframe(m, d.get(), key);
  } else {
    mj_resetData(m, d.get());
  }
  GetState(m, d.get(), x);
}

}  // namespace dexmpc
