#include "dexmpc/core/model.h"

#include <array>
#include <stdexcept>

#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

void ThrowMujocoError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + message);
}

}  // namespace

void InstallErrorHandler() { mju_user_error = ThrowMujocoError; }

void ModelDeleter::operator()(mjModel* m) const {
  SetSphereCylinderCollider(m, SphereCylinderCollider::kMuJoCo);
  mj_deleteModel(m);
}

ModelPtr LoadModel(const std::string& path, SphereCylinderCollider collider) {
  InstallErrorHandler();
  std::array<char, 1024> error{};
  mjModel* m = nullptr;
  if (path.size() > 4 && path.compare(path.size() - 4, 4, ".mjb") == 0) {
    m = mj_loadModel(path.c_str(), nullptr);
    if (!m) throw InputError(path, "", "cannot load the binary model");
  } else {
    m = mj_loadXML(path.c_str(), nullptr, error.data(), error.size());
    if (!m) {
      std::string message(error.data());
      if (message.empty()) message = "cannot load the model";
      while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
        message.pop_back();
      }
      throw InputError(path, "", message);
    }
  }
  ModelPtr model(m);
  SetSphereCylinderCollider(m, collider);
  return model;
}

ModelPtr CopyModel(const mjModel* m) {
  ModelPtr copy(mj_copyModel(nullptr, m));
  SetSphereCylinderCollider(copy.get(), SphereCylinderColliderOf(m));
  return copy;
}

DataPtr MakeData(const mjModel* m) { return DataPtr(mj_makeData(m)); }

int RequireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& file) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    const char* type_name = mju_type2Str(type);
    throw InputError(file, std::string("<") + (type_name ? type_name : "element") + " name=\"" + name + "\">",
                     "not found in the model");
  }
  return id;
}

}  // namespace dexmpc
