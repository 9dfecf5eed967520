#include "topopose/common/bvh.h"

namespace topopose {

int Bvh::find(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace topopose
