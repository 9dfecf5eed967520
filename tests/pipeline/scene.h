// A subject in a room seen by one depth sensor, for the scene tests: an
// organized cloud in the sensor's frame (x right, y down, z ahead), as a
// Kinect gives, and the truth in that frame.
#pragma once

#include "topopose/synth/render.h"
#include "topopose/synth/subject.h"
#include "topopose/synth/virtual_rig.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <limits>
#include <map>
#include <string>

namespace topopose::test {

struct Scene {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;  ///< in the sensor's frame
  std::map<std::string, Eigen::Vector3d> truth;  ///< the person's parts, sensor frame
  Eigen::AlignedBox3d person;                    ///< the person's bounds, sensor frame
  Eigen::Vector3d ball;                          ///< the ball's centre, sensor frame
};

// The floor (z = 0), the back wall, a cabinet larger than the person that
// the left edge of the view cuts, a ball on the floor, and the person in
// the A-pose; the sensor 3.4 m in front of the person at 1.1 m, 320 x 240.
inline Scene roomWithAPerson() {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  synth::PoseOptions pose;
  pose.preset = "rest";
  pose.random_turn = false;
  const synth::Subject person = synth::makeSubject(synth::SubjectKind::Human, pose, 1);
  synth::Subject room = person;
  using synth::Primitive;
  using V = Eigen::Vector3d;
  room.primitives.push_back(Primitive::ellipsoid("floor", V(0, 0, -0.05), I, V(30, 30, 0.05)));
  room.primitives.push_back(Primitive::ellipsoid("wall", V(0, 2.2, 0), I, V(30, 0.05, 30)));
  room.primitives.push_back(Primitive::ellipsoid("cabinet", V(-2.5, 0.8, 0.9), I, V(0.9, 0.7, 0.9)));
  const V ball(1.2, 0.0, 0.3);
  room.primitives.push_back(Primitive::ellipsoid("ball", ball, I, V(0.25, 0.25, 0.25)));
  const Camera cam =
      synth::lookAtCamera("sensor", V(0.2, -3.4, 1.1), V(0, 0, 0.9), V::UnitZ(), 320, 240, 240.0);
  auto toSensor = [&cam](const V& p) -> V { return cam.R * p + cam.t; };

  Scene s;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  s.cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(320, 240, pcl::PointXYZ(nan, nan, nan));
  s.cloud->is_dense = false;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      V o, d;
      synth::pixelRay(cam, u, v, o, d);
      const auto t = room.intersect(o, d);
      if (!t) continue;
      const V q = toSensor(o + *t * d);
      s.cloud->at(static_cast<std::size_t>(u), static_cast<std::size_t>(v)) =
          pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
    }
  for (const auto& [name, p] : person.truth) s.truth[name] = toSensor(p);
  const Eigen::AlignedBox3d b = person.bounds();
  for (int corner = 0; corner < 8; ++corner)
    s.person.extend(toSensor(b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner))));
  s.ball = toSensor(ball);
  return s;
}

}  // namespace topopose::test
