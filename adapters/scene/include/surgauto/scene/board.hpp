#pragma once
// The peg-and-ring board as the adapters see it: table, pegs, rings, camera. Read from the
// `board:` part of a scenario or scene YAML file (format in README.md, "Scene files").
// Frame: the robot base frame (x forward, y left, z up), metres, radians.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace surgauto::scene {

/// Ring and peg colours known to the task. Index order is stable (used in fixtures). The first four
/// are peg-and-ring's; perception looks for the others only on a board that has them.
enum class Colour : int { kRed = 0, kGreen = 1, kBlue = 2, kYellow = 3, kCyan = 4, kMagenta = 5, kPurple = 6 };
inline constexpr int kColourCount = 7;
inline constexpr int kBaseColourCount = 4;  ///< colours perception always looks for (red .. yellow)
inline constexpr int kMaxPegSlots = 12;     ///< perception slots for pegs (core::kMaxPegs)
const char* colour_name(Colour c) noexcept;               ///< "red", "green", ...
std::optional<Colour> colour_from_name(const std::string& name);
/// Nominal sRGB of each colour as painted on the simulated objects (0..255).
std::array<unsigned char, 3> colour_rgb(Colour c) noexcept;

struct Peg {
  Colour colour = Colour::kRed;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< centre of the peg's foot on the table
  double radius = 0.006;                           ///< m
  double height = 0.08;                            ///< m
  /// Its name (YAML `name`, optional; needed when another peg has its colour): the ontology's Peg
  /// individual of that name is this peg, and a ring's `target` may name it.
  std::string name;
};

struct Ring {
  Colour colour = Colour::kRed;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< centre of the torus
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit axis (lying flat: +z)
  double major_radius = 0.03;                        ///< centre of torus to centre of tube, m
  double minor_radius = 0.006;                       ///< tube radius, m
  /// The slot (peg_slots()) of the peg it is to go on (YAML `target`: a peg's colour, or its name;
  /// optional): the task's goal, which the simulator judges by; unset, the peg of its own colour
  /// (the harness fills it from the task's ontology, hasTargetPeg, and refuses a scenario that says
  /// otherwise). For a task of several stages, the peg of its last stage.
  std::optional<int> target;
  int goal() const noexcept { return target ? *target : static_cast<int>(colour); }
};

struct CameraModel {
  int width = 640;
  int height = 480;
  double fx = 615.0, fy = 615.0, cx = 320.0, cy = 240.0;
  /// Pose of the camera in the base frame; the camera looks along its +z, image x right, y down.
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  /// The eye point and target it was made from (look_at), kept so that a board can be written back.
  Eigen::Vector3d eye{0.95, 0.0, 0.55}, target{0.5, 0.0, 0.0};
  /// Points the camera from `eye` at `target` (base_from_camera = look_at(eye, target)).
  void look(const Eigen::Vector3d& from, const Eigen::Vector3d& at);
};

struct Board {
  double table_height = 0.0;  ///< z of the board surface, m
  /// Workspace box (base frame) within which rings and goals must lie.
  Eigen::Vector3d workspace_min{0.25, -0.35, -0.01};
  Eigen::Vector3d workspace_max{0.75, 0.35, 0.45};
  std::vector<Peg> pegs;
  std::vector<Ring> rings;
  CameraModel camera;
};

/// Camera pose from an eye point looking at a target, image "up" as close to `up` as possible.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

/// The paper's layout (Fig. 5): red ring with its peg to the side, blue with its peg far on the
/// diagonal, green with its peg in front; camera looking down at the board from the far side.
Board paper_board();

/// Reads a board from a YAML file: either a file whose top level is the board, or one with a
/// `board:` key (a scenario). Unknown keys, wrong types, non-finite or impossible values throw
/// io::InputError naming the file, line and key.
Board load_board(const std::string& path);

/// Parses a board from YAML text (`name` is used in error messages).
Board parse_board(const std::string& yaml_text, const std::string& name);
/// The board as YAML under a `board:` key, numbers in their shortest round-trip form: parse_board()
/// of the text gives the same board (the camera by its eye and target).
std::string format_board(const Board& board);

/// The peg of a colour on the board, or null (the first, when several pegs share it).
const Peg* peg_of_colour(const Board& board, Colour colour) noexcept;
/// How many pegs of the board have this colour.
int pegs_of_colour(const Board& board, Colour colour) noexcept;
/// The perception slot of each peg (core::Percept::pegs index): a peg whose colour no other peg
/// has takes the slot of its colour id (so a board of one peg per colour has peg i of colour i);
/// pegs of a colour several share take the slots left free, in board order.
std::vector<int> peg_slots(const Board& board);
/// The peg in a slot, or null.
const Peg* peg_in_slot(const Board& board, int slot) noexcept;
/// The slot of the peg named `name` (Peg::name), or -1.
int slot_of_peg_name(const Board& board, const std::string& name) noexcept;
/// A peg's slot from what names it: its name, or a colour only one peg has (or, on a board of one
/// peg per colour, any colour: that colour's slot). -1 when it names no peg or a shared colour.
int slot_of_peg(const Board& board, const std::string& name_or_colour) noexcept;
/// "the red peg", or "peg L1" for a named peg of a shared colour; for messages.
std::string peg_label(const Board& board, int slot);
/// The simulator's verdict "ring threaded on this peg": the ring's hole is around the peg's axis
/// (the axis passes through the hole with the tube clear of the peg: horizontal distance of the
/// centre from the axis <= major - minor - peg radius) and the ring's centre is below the peg's
/// top. A ring lying beside the peg, or resting on its top, is not threaded.
bool ring_threaded_on(const Ring& ring, const Peg& peg) noexcept;
/// ring_threaded_on() its own peg (the peg of colour ring.goal()).
bool ring_on_its_peg(const Ring& ring, const Board& board) noexcept;

}  // namespace surgauto::scene
