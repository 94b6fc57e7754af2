#pragma once
// The JSON pieces of the MCAP export (session_mcap.cpp, world_mcap.cpp): the schemas, with the
// names and fields of @foxglove/schemas (tests/mcap checks every message against those), and the
// messages' parts.
#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace surgauto::harness::mcapjson {

using nlohmann::json;

// ---- schema parts --------------------------------------------------------------------------
json number();
json integer(int64_t minimum = INT64_MIN);
json string_type();
json boolean();
json object(const std::string& title, json properties);
json array_of(json items);
json time_schema();
json vector3_schema();
json pose_schema();
json color_schema();

// ---- the schemas of the channels -----------------------------------------------------------
json frame_transforms_schema();
/// foxglove.SceneUpdate with the primitives the export draws (cubes, spheres, cylinders, lines,
/// triangles); the others are there as empty lists.
json scene_update_schema();
json log_schema();
json compressed_image_schema();
json raw_image_schema();
json camera_calibration_schema();

// ---- message parts -------------------------------------------------------------------------
json stamp(int64_t ns);
json vec(const Eigen::Vector3d& v);
json quat(double w, double x, double y, double z);
json pose(const Eigen::Isometry3d& p);
json identity_pose();
json rgba(double r, double g, double b, double a);
/// The colour of a ring or peg colour index (the board's colours), grey for none.
json colour(int32_t c, double alpha);
std::string colour_name(int32_t c);
/// A SceneEntity with every list the schema requires, empty.
json entity(int64_t ns, const std::string& frame, const std::string& id, bool frame_locked = false);
/// The update's first deletion: every entity of the topic (the message then holds the whole state).
json delete_all(int64_t ns);
/// A ring as a closed line (48 points) of its major radius around its axis, as thick as its tube.
json ring_loop(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double major, double minor, json color);
/// A cylinder primitive: pose of its centre, axis along the pose's z.
json cylinder(const Eigen::Isometry3d& p, double radius, double height, json color);
json sphere(const Eigen::Isometry3d& p, double diameter, json color);
json cube(const Eigen::Isometry3d& p, const Eigen::Vector3d& size, json color);
/// Standard base64 (RFC 4648, with padding): the JSON encoding of a Foxglove `bytes` field.
std::string base64(const uint8_t* data, std::size_t size);

}  // namespace surgauto::harness::mcapjson
