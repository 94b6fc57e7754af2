// Grounding and compilation of SWRL rules into the core rule table (rule_compiler.hpp).
#include "surgauto/knowledge/rule_compiler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>

#include "surgauto/core/task_facts.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"

namespace surgauto::knowledge {

namespace {

using core::FactSet;

// The observation vocabulary an ontology can map its entities onto (surgautoRole "observe:<name>").
// kRingBool: a boolean data property of a ring (ring_on_peg, attempts_exhausted, ring_seen_recently,
// ring_out_of_reach, pushes_exhausted); kNextRing and
// kTargetRing: an object property from the task to a ring; kCurrentAction: to an action.
enum class Observed { kNone, kScalar, kRingBool, kNextRing, kTargetRing, kCurrentAction };
struct ObservedRole {
  const char* name;
  Observed kind;
  int fact;  // scalar: its index; per ring/action: the base index
  EntityKind entity;
};
constexpr ObservedRole kObservedRoles[] = {
    {"ee_at_start", Observed::kScalar, core::kFactEeAtStart, EntityKind::kDataProperty},
    {"gripper_open", Observed::kScalar, core::kFactGripperOpen, EntityKind::kDataProperty},
    {"gripper_holds_ring", Observed::kScalar, core::kFactGripperHoldsRing, EntityKind::kDataProperty},
    {"gripper_moving", Observed::kScalar, core::kFactGripperMoving, EntityKind::kDataProperty},
    {"tracking_valid", Observed::kScalar, core::kFactTrackingValid, EntityKind::kDataProperty},
    {"all_rings_placed", Observed::kScalar, core::kFactAllRingsPlaced, EntityKind::kDataProperty},
    {"ring_on_peg", Observed::kRingBool, core::kFactRingOnPeg, EntityKind::kDataProperty},
    {"attempts_exhausted", Observed::kRingBool, core::kFactRingExhausted, EntityKind::kDataProperty},
    {"ring_seen_recently", Observed::kRingBool, core::kFactRingSeenRecently, EntityKind::kDataProperty},
    {"pegs_known", Observed::kScalar, core::kFactPegsKnown, EntityKind::kDataProperty},
    {"wait_expired", Observed::kScalar, core::kFactWaitExpired, EntityKind::kDataProperty},
    {"looks_exhausted", Observed::kScalar, core::kFactLooksExhausted, EntityKind::kDataProperty},
    {"awaits_placement", Observed::kScalar, core::kFactAwaitsPlacement, EntityKind::kDataProperty},
    {"stage_rings_placed", Observed::kScalar, core::kFactStageRingsPlaced, EntityKind::kDataProperty},
    {"final_stage", Observed::kScalar, core::kFactFinalStage, EntityKind::kDataProperty},
    {"placements_seen", Observed::kScalar, core::kFactPlacementsSeen, EntityKind::kDataProperty},
    {"ring_out_of_reach", Observed::kRingBool, core::kFactRingOutOfReach, EntityKind::kDataProperty},
    {"pushes_exhausted", Observed::kRingBool, core::kFactPushesExhausted, EntityKind::kDataProperty},
    {"motion_done", Observed::kScalar, core::kFactMotionDone, EntityKind::kDataProperty},
    {"next_ring", Observed::kNextRing, core::kFactNextRing, EntityKind::kObjectProperty},
    {"target_ring", Observed::kTargetRing, core::kFactTargetRing, EntityKind::kObjectProperty},
    {"current_action", Observed::kCurrentAction, core::kFactCurrentAction, EntityKind::kObjectProperty},
};

// What the controller reads from the rules besides the action (surgautoRole "conclude:<name>" on
// a class a rule head asserts of the task; core::Conclusion). Every one is required.
constexpr const char* kConclusionRoles[core::kConclusionCount] = {"awaits_sighting", "next_stage", "placement_unseen"};

enum class Role {
  kNone, kObserved, kConclusion, kDecideAction, kDecideTarget, kOpensGripper, kTargetPeg, kColour, kMaxGraspAttempts, kMaxLookAttempts,
  kMaxPushAttempts, kMotion, kGesture, kObstacleRadius
};
// Roles of static task data: read from the assertions, never concluded by a rule; a rule body
// may test them like any other asserted property.
bool is_task_data(Role r) {
  return r == Role::kOpensGripper || r == Role::kTargetPeg || r == Role::kColour || r == Role::kMaxGraspAttempts ||
         r == Role::kMaxLookAttempts || r == Role::kMaxPushAttempts ||
         r == Role::kMotion || r == Role::kGesture || r == Role::kObstacleRadius;
}

constexpr const char* kXsdNs = "http://www.w3.org/2001/XMLSchema#";
// The XSD datatypes whose values are integers (xsd:integer and the types derived from it).
bool is_xsd_integer_type(const std::string& iri) {
  static const char* const kTypes[] = {"integer", "int", "long", "short", "byte", "nonNegativeInteger", "positiveInteger",
                                       "unsignedLong", "unsignedInt", "unsignedShort", "unsignedByte"};
  for (const char* t : kTypes)
    if (iri == std::string(kXsdNs) + t) return true;
  return false;
}
// An integer literal ([+-]?digits, the XSD lexical form) that fits in an int32.
bool parse_int32(const std::string& s, int32_t& out) {
  std::size_t i = 0;
  bool negative = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  if (i == s.size()) return false;
  long long v = 0;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
    if (v > 2147483648LL) return false;
  }
  if (negative) v = -v;
  if (v > 2147483647LL || v < -2147483648LL) return false;
  out = static_cast<int32_t>(v);
  return true;
}

constexpr const char* kXsdBoolean = "http://www.w3.org/2001/XMLSchema#boolean";
constexpr const char* kOwlThing = "http://www.w3.org/2002/07/owl#Thing";
// Bounds on grounding work, so that no input can make the loader run for long.
constexpr std::size_t kMaxRuleVariables = 8;
constexpr long long kMaxGroundingSteps = 500000;  // over all rules together

struct Ground {
  FactSet require, forbid, derive;
  int action = -1;
  int target = -1;
  int priority = 0;
  int source = -1;
  std::string name;
  std::vector<int> needs_derived;  // derived facts in require
};

class Compiler {
 public:
  explicit Compiler(const Ontology& o) : o_(o) {}

  CompiledKnowledge run() {
    roles();
    thresholds();
    hierarchy();
    individuals();
    max_count(max_attempts_prop_, "data:max_grasp_attempts", "grasp attempts", core::kFactRingExhausted, "attempts_exhausted",
              thresholds_.max_grasp_attempts);
    max_count(max_looks_prop_, "data:max_look_attempts", "look attempts", core::kFactLooksExhausted, "looks_exhausted",
              thresholds_.max_look_attempts);
    max_count(max_pushes_prop_, "data:max_push_attempts", "push attempts", core::kFactPushesExhausted, "pushes_exhausted",
              thresholds_.max_push_attempts);
    for (std::size_t i = 0; i < o_.rules.size(); ++i) derived_predicates(o_.rules[i]);
    for (std::size_t i = 0; i < o_.rules.size(); ++i) ground(static_cast<int>(i));
    drop_unreachable();
    conclusions();
    order();
    conflicts();
    return emit();
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const { throw io::InputError(o_.file, line, 0, what); }

  const Entity* entity(const std::string& iri) const {
    const auto it = o_.entities.find(iri);
    return it == o_.entities.end() ? nullptr : &it->second;
  }

  // --- roles ------------------------------------------------------------------------------------
  void roles() {
    for (const AnnotationAssertion& a : o_.annotation_assertions) {
      if (short_name(a.property) != "surgautoRole") continue;
      const Entity* e = entity(a.subject);
      if (e == nullptr) fail(a.line, "surgautoRole given to undeclared entity " + short_name(a.subject));
      Role role = Role::kNone;
      EntityKind want = EntityKind::kClass;
      if (a.value.compare(0, 8, "observe:") == 0) {
        // A comma-separated list of facts, each optionally negated with '!'.
        std::vector<std::pair<const ObservedRole*, bool>> lits;
        std::string list = a.value.substr(8);
        std::size_t pos = 0;
        while (pos <= list.size()) {
          const std::size_t comma = list.find(',', pos);
          std::string item = list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
          const bool positive = item.empty() || item[0] != '!';
          if (!positive) item.erase(0, 1);
          const ObservedRole* found = nullptr;
          for (const ObservedRole& r : kObservedRoles)
            if (item == r.name) found = &r;
          if (found == nullptr) fail(a.line, "unknown observed fact '" + item + "' (see docs/knowledge.md for the vocabulary)");
          lits.emplace_back(found, positive);
          if (comma == std::string::npos) break;
          pos = comma + 1;
        }
        role = Role::kObserved;
        if (e->kind == EntityKind::kClass) {
          want = EntityKind::kClass;
          for (const auto& l : lits)
            if (l.first->kind != Observed::kScalar)
              fail(a.line, std::string("the observed fact ") + l.first->name + " is per ring or action: map it onto a property, not a class");
          observed_class_[a.subject] = lits;
        } else {
          if (lits.size() != 1 || !lits[0].second)
            fail(a.line, "an observed property maps onto exactly one fact, without '!'");
          want = lits[0].first->entity;
          observed_[a.subject] = lits[0].first;
        }
      } else if (a.value.compare(0, 9, "conclude:") == 0) {
        const std::string name = a.value.substr(9);
        int c = -1;
        for (int i = 0; i < core::kConclusionCount; ++i)
          if (name == kConclusionRoles[i]) c = i;
        if (c < 0) fail(a.line, "unknown conclusion '" + name + "' (awaits_sighting, next_stage or placement_unseen)");
        if (!conclusion_class_[static_cast<std::size_t>(c)].empty())
          fail(a.line, "two classes have surgautoRole '" + a.value + "'");
        conclusion_class_[static_cast<std::size_t>(c)] = a.subject;
        role = Role::kConclusion;
        want = EntityKind::kClass;
      } else if (a.value == "decide:action") {
        role = Role::kDecideAction;
        want = EntityKind::kObjectProperty;
      } else if (a.value == "decide:target_ring") {
        role = Role::kDecideTarget;
        want = EntityKind::kClass;
      } else if (a.value == "data:opens_gripper") {
        role = Role::kOpensGripper;
        want = EntityKind::kDataProperty;
        opens_gripper_prop_ = a.subject;
      } else if (a.value == "data:target_peg") {
        role = Role::kTargetPeg;
        want = EntityKind::kObjectProperty;
        target_peg_prop_ = a.subject;
      } else if (a.value.rfind("data:target_peg:", 0) == 0) {
        // A later stage's target: data:target_peg:2 for the second stage, ... (the first is data:target_peg).
        const std::string n = a.value.substr(std::string("data:target_peg:").size());
        const int stage = n.size() == 1 && n[0] >= '2' && n[0] <= '9' ? n[0] - '1' : -1;
        if (stage < 1 || stage >= core::kMaxStages)
          fail(a.line, "surgautoRole '" + a.value + "': the stage must be 2 .. kMaxStages = " + std::to_string(core::kMaxStages));
        if (!stage_peg_prop_[static_cast<std::size_t>(stage)].empty())
          fail(a.line, "two object properties have surgautoRole '" + a.value + "'");
        role = Role::kTargetPeg;
        want = EntityKind::kObjectProperty;
        stage_peg_prop_[static_cast<std::size_t>(stage)] = a.subject;
      } else if (a.value == "data:colour") {
        role = Role::kColour;
        want = EntityKind::kObjectProperty;
        colour_prop_ = a.subject;
      } else if (a.value == "data:motion") {
        role = Role::kMotion;
        want = EntityKind::kDataProperty;
        motion_prop_ = a.subject;
      } else if (a.value == "data:gesture") {
        role = Role::kGesture;
        want = EntityKind::kDataProperty;
        gesture_prop_ = a.subject;
      } else if (a.value == "data:obstacle_radius") {
        role = Role::kObstacleRadius;
        want = EntityKind::kDataProperty;
        radius_prop_ = a.subject;
      } else if (a.value == "data:max_grasp_attempts") {
        role = Role::kMaxGraspAttempts;
        want = EntityKind::kDataProperty;
        max_attempts_prop_ = a.subject;
      } else if (a.value == "data:max_look_attempts") {
        role = Role::kMaxLookAttempts;
        want = EntityKind::kDataProperty;
        max_looks_prop_ = a.subject;
      } else if (a.value == "data:max_push_attempts") {
        role = Role::kMaxPushAttempts;
        want = EntityKind::kDataProperty;
        max_pushes_prop_ = a.subject;
      } else {
        fail(a.line, "unknown surgautoRole '" + a.value + "'");
      }
      if (e->kind != want)
        fail(a.line, "surgautoRole '" + a.value + "' needs a " + entity_kind_name(want) + ", " + short_name(a.subject) +
                         " is a " + entity_kind_name(e->kind));
      if (role_.count(a.subject) && role_[a.subject] != role) fail(a.line, short_name(a.subject) + " has two surgautoRoles");
      role_[a.subject] = role;
    }
    if (opens_gripper_prop_.empty()) fail(0, "no data property has surgautoRole 'data:opens_gripper'");
    if (target_peg_prop_.empty()) fail(0, "no object property has surgautoRole 'data:target_peg'");
    if (motion_prop_.empty()) fail(0, "no data property has surgautoRole 'data:motion' (what each action runs)");
    if (radius_prop_.empty()) fail(0, "no data property has surgautoRole 'data:obstacle_radius'");
    for (int c = 0; c < core::kConclusionCount; ++c) {
      if (conclusion_class_[static_cast<std::size_t>(c)].empty())
        fail(0, std::string("no class has surgautoRole 'conclude:") + kConclusionRoles[c] +
                    "' (the controller reads it from the rules: docs/knowledge.md; a session recorded before it existed does not replay, re-record it from its scenario)");
      derived_.insert(conclusion_class_[static_cast<std::size_t>(c)]);  // only rule heads assert it
    }
  }
  Role role(const std::string& iri) const {
    const auto it = role_.find(iri);
    return it == role_.end() ? Role::kNone : it->second;
  }


  // --- thresholds: the datatype restrictions of the observed classes ---------------------------
  struct Interval {
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    bool lo_incl = false, hi_incl = false;
    bool operator==(const Interval& o) const {
      return lo == o.lo && hi == o.hi && lo_incl == o.lo_incl && hi_incl == o.hi_incl;
    }
  };
  static std::string text(const Interval& i) {
    const auto num = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.17g", v);
      return std::string(b);
    };
    std::string s = i.lo_incl ? "[" : "(";
    s.append(i.lo == -HUGE_VAL ? "-inf" : num(i.lo)).append(", ").append(i.hi == HUGE_VAL ? "inf" : num(i.hi));
    return s.append(i.hi_incl ? "]" : ")");
  }
  static std::string lits_name(const std::vector<std::pair<const ObservedRole*, bool>>& lits) {
    std::string s;
    for (const auto& [o, positive] : lits) s.append(s.empty() ? "" : ",").append(positive ? "" : "!").append(o->name);
    return s;
  }

  // The interval that core's predicates give each supported combination of gripper and
  // end-effector facts, under thresholds t; false for a combination no predicate computes.
  static bool core_interval(const std::string& lits, const core::FactThresholds& t, Interval& out) {
    out = Interval{};
    if (lits == "ee_at_start") { out.lo = 0.0; out.lo_incl = true; out.hi = t.start_tolerance; out.hi_incl = true; }
    else if (lits == "gripper_open") { out.lo = t.open_width; out.lo_incl = true; }
    else if (lits == "!gripper_open") { out.hi = t.open_width; }
    else if (lits == "gripper_holds_ring") { out.lo = t.ring_width_min; out.lo_incl = true; out.hi = t.open_width; }
    else if (lits == "!gripper_open,!gripper_holds_ring" || lits == "!gripper_holds_ring,!gripper_open") { out.hi = t.ring_width_min; }
    else return false;
    return true;
  }

  void thresholds() {
    std::vector<std::tuple<const DataRangeClass*, std::string, Interval>> classes;
    for (const DataRangeClass& d : o_.data_range_classes) {
      const auto it = observed_class_.find(d.cls);
      if (it == observed_class_.end()) continue;
      if (d.datatype != "http://www.w3.org/2001/XMLSchema#double")
        fail(d.line, "the observed class " + short_name(d.cls) + " must restrict an xsd:double");
      Interval i;
      for (const Facet& f : d.facets) {
        if (f.name == "minInclusive" || f.name == "minExclusive") { i.lo = f.value; i.lo_incl = f.name == "minInclusive"; }
        else if (f.name == "maxInclusive" || f.name == "maxExclusive") { i.hi = f.value; i.hi_incl = f.name == "maxInclusive"; }
        else fail(d.line, "unsupported facet " + f.name + " in the definition of " + short_name(d.cls));
      }
      classes.emplace_back(&d, lits_name(it->second), i);
    }
    // A distance is never negative: "at most the tolerance" also reads as [0, tolerance].
    core::FactThresholds t;
    std::string width_property, distance_property;
    for (auto& [d, lits, i] : classes) {
      const bool distance = lits == "ee_at_start";
      std::string& prop = distance ? distance_property : width_property;
      if (!prop.empty() && prop != d->property)
        fail(d->line, short_name(d->cls) + " restricts " + short_name(d->property) + ", other classes of the same measurement restrict " + short_name(prop));
      prop = d->property;
      if (distance && i.lo == -HUGE_VAL) { i.lo = 0.0; i.lo_incl = true; }
      if (lits == "ee_at_start") t.start_tolerance = i.hi;
      if (lits == "gripper_open") t.open_width = i.lo;
      if (lits == "gripper_holds_ring") t.ring_width_min = i.lo;
    }
    if (!(t.start_tolerance > 0.0) || !(t.ring_width_min >= 0.0) || !(t.ring_width_min < t.open_width))
      fail(0, "the thresholds need start tolerance > 0 and 0 <= ring width < open width");
    for (const auto& [d, lits, i] : classes) {
      Interval want;
      if (!core_interval(lits, t, want))
        fail(d->line, "no core predicate computes " + lits + " (the role of " + short_name(d->cls) + ")");
      if (!(want == i))
        fail(d->line, short_name(d->cls) + " restricts " + short_name(d->property) + " to " + text(i) + ", but core computes " +
                          lits + " as " + text(want) + " with the thresholds of this ontology");
    }
    thresholds_ = t;
  }
  // --- static facts -----------------------------------------------------------------------------
  void hierarchy() {
    for (const SubClass& s : o_.subclasses) supers_[s.sub].insert(s.super);
    for (const SubProperty& s : o_.subproperties) super_props_[s.sub].insert(s.super);
  }
  std::set<std::string> closure(const std::map<std::string, std::set<std::string>>& up, const std::string& start) const {
    std::set<std::string> seen{start};
    std::vector<std::string> todo{start};
    while (!todo.empty()) {
      const std::string c = todo.back();
      todo.pop_back();
      const auto it = up.find(c);
      if (it == up.end()) continue;
      for (const std::string& s : it->second)
        if (seen.insert(s).second) todo.push_back(s);
    }
    return seen;
  }

  void individuals() {
    for (const ClassAssertion& a : o_.class_assertions)
      for (const std::string& c : closure(supers_, a.cls)) types_[a.individual].insert(c);
    for (const ObjectAssertion& a : o_.object_assertions)
      for (const std::string& p : closure(super_props_, a.property)) links_.insert({p, a.subject, a.object});
    for (const DataAssertion& a : o_.data_assertions) values_.insert({a.property, a.subject, a.datatype + "|" + a.literal});

    // Actions: the individuals with a data:motion value, in the order of those assertions.
    for (const DataAssertion& d : o_.data_assertions) {
      if (d.property != motion_prop_) continue;
      if (action_.count(d.subject)) fail(d.line, short_name(d.subject) + " has two " + short_name(motion_prop_) + " values");
      if (static_cast<int>(actions_.size()) >= core::kMaxActions)
        fail(d.line, "more actions than core's capacity kMaxActions = " + std::to_string(core::kMaxActions));
      core::ActionSpec spec;
      bool known = false;
      for (int m = 0; m < core::kActionMotionCount; ++m)
        if (d.literal == core::motion_name(static_cast<core::ActionMotion>(m))) {
          spec.motion = static_cast<core::ActionMotion>(m);
          known = true;
        }
      if (!known)
        fail(d.line, short_name(motion_prop_) + " of " + short_name(d.subject) + " is '" + d.literal +
                         "': the core's motions are to_start, grasp, place, release, finish, abort, look_aside and push");
      action_[d.subject] = static_cast<int>(actions_.size());
      actions_.push_back(d.subject);
      action_line_.push_back(d.line);
      table_.actions[actions_.size() - 1] = spec;
    }
    // Rings and pegs in the order of their class assertions.
    for (const ClassAssertion& a : o_.class_assertions) {
      const auto& t = types_[a.individual];
      const auto has = [&](const char* n) {
        return std::any_of(t.begin(), t.end(), [&](const std::string& c) { return short_name(c) == n; });
      };
      if (has("Ring") && !ring_.count(a.individual)) {
        ring_[a.individual] = static_cast<int>(rings_.size());
        rings_.push_back(a.individual);
        ring_line_.push_back(a.line);
      }
      if (has("Peg") && !peg_.count(a.individual)) {
        peg_[a.individual] = static_cast<int>(pegs_.size());
        pegs_.push_back(a.individual);
      }
      // An action's name is the class it is first asserted in (MoveAndGrasp for move_and_grasp).
      if (action_.count(a.individual) && !action_class_.count(a.individual)) action_class_[a.individual] = short_name(a.cls);
    }
    if (rings_.empty()) fail(0, "no individual of class Ring");
    if (static_cast<int>(rings_.size()) > core::kMaxRings)
      fail(ring_line_[static_cast<std::size_t>(core::kMaxRings)],
           "more rings than core's capacity kMaxRings = " + std::to_string(core::kMaxRings));
    if (static_cast<int>(pegs_.size()) > core::kMaxPegs)
      fail(0, "more pegs than core's capacity kMaxPegs = " + std::to_string(core::kMaxPegs));
    if (actions_.empty()) fail(0, "no action: no individual has a " + short_name(motion_prop_) + " value");
    table_.action_count = static_cast<int32_t>(actions_.size());
    table_.initial_action = -1;
    for (std::size_t k = 0; k < actions_.size() && table_.initial_action < 0; ++k)
      if (table_.actions[k].motion == core::ActionMotion::kToStart) table_.initial_action = static_cast<int8_t>(k);
    if (table_.initial_action < 0) fail(action_line_[0], "no action has the motion to_start (the task starts in the first one that has)");
    // Ring r's peg by the object property prop (exactly one); `which` names it in the errors.
    auto peg_by = [&](const std::string& prop, std::size_t r, const std::string& which) {
      int peg = -1;
      for (const auto& l : links_)
        if (std::get<0>(l) == prop && std::get<1>(l) == rings_[r] && peg_.count(std::get<2>(l))) {
          if (peg >= 0 && peg != peg_.at(std::get<2>(l))) fail(ring_line_[r], short_name(rings_[r]) + " has two " + which);
          peg = peg_.at(std::get<2>(l));
        }
      if (peg < 0) fail(ring_line_[r], short_name(rings_[r]) + " has no " + which + " (" + short_name(prop) + ")");
      return static_cast<int8_t>(peg);
    };
    for (std::size_t r = 0; r < rings_.size(); ++r) table_.ring_peg[r] = peg_by(target_peg_prop_, r, "target peg");
    // Later stages: each ring's peg of that stage, every stage up to the last one named.
    table_.stage_count = 1;
    for (int st = 1; st < core::kMaxStages; ++st) {
      const std::string& prop = stage_peg_prop_[static_cast<std::size_t>(st)];
      if (prop.empty()) continue;
      if (table_.stage_count != st)
        fail(0, "surgautoRole 'data:target_peg:" + std::to_string(st + 1) + "' without 'data:target_peg:" +
                    std::to_string(table_.stage_count + 1) + "' (the stages follow each other)");
      for (std::size_t r = 0; r < rings_.size(); ++r)
        table_.stage_ring_peg[static_cast<std::size_t>(st)][r] = peg_by(prop, r, "peg in stage " + std::to_string(st + 1));
      table_.stage_count = st + 1;
    }
    for (std::size_t k = 0; k < actions_.size(); ++k) {
      const std::string& a = actions_[k];
      core::ActionSpec& spec = table_.actions[k];
      const int line = action_line_[k];
      // The gripper command (xsd:boolean, required).
      int v = -1;
      for (const DataAssertion& d : o_.data_assertions)
        if (d.property == opens_gripper_prop_ && d.subject == a) {
          if (d.datatype == kXsdBoolean && (d.literal == "true" || d.literal == "1")) v = 1;
          else if (d.datatype == kXsdBoolean && (d.literal == "false" || d.literal == "0")) v = 0;
          else fail(d.line, short_name(opens_gripper_prop_) + " of " + short_name(a) + " must be an xsd:boolean");
        }
      // A look aside runs beside the current action, with its gripper command and potentials: it
      // needs neither of its own.
      const bool look = spec.motion == core::ActionMotion::kLookAside;
      if (v < 0 && !look) fail(line, "action " + short_name(a) + " has no " + short_name(opens_gripper_prop_) + " value");
      spec.opens_gripper = v != 0;
      // The obstacle radius while it runs (xsd:double, metres, required).
      bool radius = false;
      for (const DataAssertion& d : o_.data_assertions)
        if (d.property == radius_prop_ && d.subject == a) {
          double r = 0.0;
          if (!parse_metres(d, r))
            fail(d.line, short_name(radius_prop_) + " of " + short_name(a) + " must be a number of metres in (0, 1], found '" +
                             d.literal + "'");
          spec.obstacle_radius = r;
          radius = true;
        }
      if (!radius && !look) fail(line, "action " + short_name(a) + " has no " + short_name(radius_prop_) + " value (metres)");
      // The learned gesture (optional: without one a grasp or place moves by the straight DMP).
      for (const DataAssertion& d : o_.data_assertions) {
        if (gesture_prop_.empty() || d.property != gesture_prop_ || d.subject != a) continue;
        if (!core::is_targeted(spec.motion))
          fail(d.line, "action " + short_name(a) + " runs the motion " + core::motion_name(spec.motion) +
                           ", which uses no gesture (only grasp, place and push do)");
        if (spec.gesture >= 0) fail(d.line, "action " + short_name(a) + " has two " + short_name(gesture_prop_) + " values");
        if (!is_gesture_name(d.literal))
          fail(d.line, short_name(gesture_prop_) + " of " + short_name(a) + " is '" + d.literal +
                           "': a gesture name is letters, digits, '_' and '-' (the file dmps/<name>.dmp.json)");
        const auto it = std::find(gestures_.begin(), gestures_.end(), d.literal);
        if (it == gestures_.end()) {
          if (static_cast<int>(gestures_.size()) >= core::kMaxGestures)
            fail(d.line, "more gestures than core's capacity kMaxGestures = " + std::to_string(core::kMaxGestures));
          gestures_.push_back(d.literal);
        }
        spec.gesture = static_cast<int8_t>(std::find(gestures_.begin(), gestures_.end(), d.literal) - gestures_.begin());
      }
    }
  }

  static bool is_gesture_name(const std::string& n) {
    if (n.empty() || n.size() > 64) return false;
    return std::all_of(n.begin(), n.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
  }
  static bool parse_metres(const DataAssertion& d, double& out) {
    const std::string t = d.datatype;
    if (t != std::string(kXsdNs) + "double" && t != std::string(kXsdNs) + "decimal" && t != std::string(kXsdNs) + "float")
      return false;
    char* end = nullptr;
    const double v = std::strtod(d.literal.c_str(), &end);
    if (d.literal.empty() || end != d.literal.c_str() + d.literal.size() || !std::isfinite(v) || !(v > 0.0) || v > 1.0)
      return false;
    out = v;
    return true;
  }

  // A maximum count (of grasp attempts per ring, of looks aside per wait): the integer value of the
  // property with surgautoRole `role` (on the task individual), at least 1. Needed only when a rule
  // tests the fact it bounds (`fact`, the observed `fact_name`); otherwise core's default stays.
  void max_count(const std::string& prop, const char* role, const char* what_of, int fact, const char* fact_name, int32_t& into) {
    const DataAssertion* found = nullptr;
    if (!prop.empty())
      for (const DataAssertion& d : o_.data_assertions) {
        if (d.property != prop) continue;
        const std::string what = short_name(d.property) + " of " + short_name(d.subject);
        int32_t v = 0;
        if (!is_xsd_integer_type(d.datatype) || !parse_int32(d.literal, v))
          fail(d.line, what + " must be an integer literal (xsd:integer), found '" + d.literal + "'");
        if (v < 1) fail(d.line, what + " is " + d.literal + ": the maximum of " + what_of + " must be at least 1");
        if (found != nullptr && v != into)
          fail(d.line, what + " is " + d.literal + ", but line " + std::to_string(found->line) + " already gives " + std::to_string(into));
        into = v;
        found = &d;
      }
    if (found != nullptr) return;
    for (const Rule& r : o_.rules)
      for (const Atom& a : r.body) {
        const auto it = observed_.find(a.predicate);
        if (it == observed_.end() || it->second->fact != fact) continue;
        fail(a.line, "rule " + r.label + " tests " + short_name(a.predicate) + " (" + fact_name + "), but " +
                         (prop.empty() ? std::string("no data property has surgautoRole '") + role + "'"
                                       : "no individual has a " + short_name(prop) + " value"));
      }
  }

  // Predicates that some rule head concludes and that have no role: derived facts.
  void derived_predicates(const Rule& r) {
    for (const Atom& a : r.head) {
      const Role ro = role(a.predicate);
      if (ro == Role::kObserved) fail(a.line, "a rule head cannot assert the observed fact " + short_name(a.predicate));
      if (is_task_data(ro))
        fail(a.line, "a rule head cannot change the task data " + short_name(a.predicate));
      if (ro == Role::kNone || ro == Role::kConclusion) {
        if (a.kind == AtomKind::kDataProperty) fail(a.line, "a rule head cannot derive a data property value");
        derived_.insert(a.predicate);
      }
    }
  }

  // --- grounding ---------------------------------------------------------------------------------
  // Static: tested once while grounding, from the assertions (task data included).
  bool is_static(const Atom& a) const {
    const Role ro = role(a.predicate);
    return (ro == Role::kNone || is_task_data(ro)) && !derived_.count(a.predicate);
  }

  static bool parse_bool(const Atom& a, bool& value) {
    if (a.datatype != kXsdBoolean) return false;
    if (a.literal == "true" || a.literal == "1") value = true;
    else if (a.literal == "false" || a.literal == "0") value = false;
    else return false;
    return true;
  }
  std::string data_key(const Atom& a) const {
    bool b = false;
    if (parse_bool(a, b)) return a.datatype + "|" + (b ? "true" : "false");
    return a.datatype + "|" + a.literal;
  }

  bool static_holds(const Atom& a, const std::map<std::string, std::string>& env) const {
    const auto val = [&](const Term& t) { return t.variable ? env.at(t.iri) : t.iri; };
    switch (a.kind) {
      case AtomKind::kClass: {
        if (a.predicate == kOwlThing) return true;
        const auto it = types_.find(val(a.subject));
        return it != types_.end() && it->second.count(a.predicate) > 0;
      }
      case AtomKind::kObjectProperty: return links_.count({a.predicate, val(a.subject), val(a.object)}) > 0;
      case AtomKind::kDataProperty: return values_.count({a.predicate, val(a.subject), data_key(a)}) > 0;
    }
    return false;
  }

  int derived_fact(const std::string& key, int line) {
    const auto it = derived_index_.find(key);
    if (it != derived_index_.end()) return it->second;
    const int index = core::kFirstDerivedFact + static_cast<int>(derived_index_.size());
    if (index >= core::kMaxFacts)
      fail(line, "more facts than core's capacity kMaxFacts = " + std::to_string(core::kMaxFacts));
    derived_index_[key] = index;
    derived_names_[index] = key;
    return index;
  }

  // Maps a dynamic body atom under env to its fact; returns false when the fact cannot exist
  // (an observed per-ring fact about an individual that is not a ring, ...): the grounding is void.
  bool body_fact(const Atom& a, const std::map<std::string, std::string>& env, Ground& g) {
    const auto val = [&](const Term& t) { return t.variable ? env.at(t.iri) : t.iri; };
    if (derived_.count(a.predicate)) {
      std::string key = short_name(a.predicate) + "(" + short_name(val(a.subject));
      if (a.kind == AtomKind::kObjectProperty) key.append(",").append(short_name(val(a.object)));
      key += ")";
      const int f = derived_fact(key, a.line);
      g.require.set(f);
      g.needs_derived.push_back(f);
      return true;
    }
    const Role ro = role(a.predicate);
    if (ro == Role::kDecideAction || ro == Role::kDecideTarget)
      fail(a.line, "a rule body cannot test the decision " + short_name(a.predicate) + " (only heads conclude it)");
    if (a.kind == AtomKind::kClass) {
      for (const auto& [obs, positive] : observed_class_.at(a.predicate)) {
        if (positive) g.require.set(obs->fact);
        else g.forbid.set(obs->fact);
        if (g.require.test(obs->fact) && g.forbid.test(obs->fact)) return false;
      }
      return true;
    }
    const ObservedRole& obs = *observed_.at(a.predicate);
    bool value = true;
    if (a.kind == AtomKind::kDataProperty && !parse_bool(a, value))
      fail(a.line, "the observed fact " + short_name(a.predicate) + " compares with an xsd:boolean literal, found '" + a.literal + "'");
    int fact = -1;
    switch (obs.kind) {
      case Observed::kScalar: fact = obs.fact; break;
      case Observed::kRingBool: {
        const auto r = ring_.find(val(a.subject));
        if (r == ring_.end()) return false;
        fact = obs.fact + r->second;
        break;
      }
      case Observed::kNextRing:
      case Observed::kTargetRing: {
        const auto r = ring_.find(val(a.object));
        if (r == ring_.end()) return false;
        fact = obs.fact + r->second;
        break;
      }
      case Observed::kCurrentAction: {
        const auto k = action_.find(val(a.object));
        if (k == action_.end()) return false;
        fact = obs.fact + k->second;
        break;
      }
      case Observed::kNone: return false;
    }
    if (value) g.require.set(fact);
    else g.forbid.set(fact);
    if (g.require.test(fact) && g.forbid.test(fact)) return false;  // needs both true and false
    return true;
  }

  void head_facts(const Rule& r, const std::map<std::string, std::string>& env, Ground& g) {
    const auto val = [&](const Term& t) { return t.variable ? env.at(t.iri) : t.iri; };
    for (const Atom& a : r.head) {
      const Role ro = role(a.predicate);
      if (ro == Role::kDecideAction) {
        if (a.kind != AtomKind::kObjectProperty) fail(a.line, "the action decision must be an object property atom");
        const auto k = action_.find(val(a.object));
        if (k == action_.end()) fail(a.line, short_name(val(a.object)) + " is not an action individual");
        if (g.action >= 0 && g.action != k->second) fail(a.line, "a rule head chooses two actions");
        g.action = k->second;
      } else if (ro == Role::kDecideTarget) {
        const auto ring = ring_.find(val(a.subject));
        if (ring == ring_.end()) fail(a.line, short_name(val(a.subject)) + " is not a ring, so it cannot be the target ring");
        if (g.target >= 0 && g.target != ring->second) fail(a.line, "a rule head chooses two target rings");
        g.target = ring->second;
      } else {
        std::string key = short_name(a.predicate) + "(" + short_name(val(a.subject));
        if (a.kind == AtomKind::kObjectProperty) key.append(",").append(short_name(val(a.object)));
        key += ")";
        g.derive.set(derived_fact(key, a.line));
      }
    }
    if (g.target >= 0 && g.action < 0) fail(r.line, "rule " + r.label + " names a target ring but no action");
  }

  void ground(int index) {
    const Rule& r = o_.rules[static_cast<std::size_t>(index)];
    std::vector<std::string> vars;
    for (const Atom& a : r.body)
      for (const Term* t : {&a.subject, &a.object})
        if ((t == &a.subject || a.kind == AtomKind::kObjectProperty) && t->variable &&
            std::find(vars.begin(), vars.end(), t->iri) == vars.end())
          vars.push_back(t->iri);
    // Each static atom is tested at the depth where its last variable is bound.
    const auto depth_of = [&](const Atom& a) {
      int d = -1;
      for (const Term* t : {&a.subject, &a.object})
        if ((t == &a.subject || a.kind == AtomKind::kObjectProperty) && t->variable)
          d = std::max(d, static_cast<int>(std::find(vars.begin(), vars.end(), t->iri) - vars.begin()));
      return d;
    };
    std::vector<std::vector<const Atom*>> checks(vars.size() + 1);
    for (const Atom& a : r.body)
      if (is_static(a)) checks[static_cast<std::size_t>(depth_of(a) + 1)].push_back(&a);

    if (vars.size() > kMaxRuleVariables)
      fail(r.line, "rule " + r.label + " has " + std::to_string(vars.size()) + " variables, more than " +
                       std::to_string(kMaxRuleVariables));
    std::map<std::string, std::string> env;

    const std::function<void(std::size_t)> bind = [&](std::size_t depth) {
      if (++grounding_steps_ > kMaxGroundingSteps)
        fail(r.line, "grounding the rules needs more than " + std::to_string(kMaxGroundingSteps) +
                         " steps (at rule " + r.label + "): constrain the variables with class atoms");
      for (const Atom* a : checks[depth])
        if (!static_holds(*a, env)) return;
      if (depth == vars.size()) {
        emit_ground(index, r, env);
        return;
      }
      for (const std::string& ind : o_.individual_order) {
        env[vars[depth]] = ind;
        bind(depth + 1);
      }
      env.erase(vars[depth]);
    };
    bind(0);
  }

  void emit_ground(int index, const Rule& r, const std::map<std::string, std::string>& env) {
    Ground g;
    g.source = index;
    g.priority = r.priority;
    for (const Atom& a : r.body)
      if (!is_static(a) && !body_fact(a, env, g)) return;
    head_facts(r, env, g);
    if (g.action < 0 && g.derive.empty()) fail(r.line, "rule " + r.label + " concludes nothing");
    // The name: label plus the rings it was ground for.
    g.name = r.label;
    std::string rings;
    for (const auto& [var, ind] : env)
      if (ring_.count(ind)) rings.append(rings.empty() ? "" : ",").append(short_name(ind));
    if (!rings.empty()) g.name.append("[").append(rings).append("]");
    for (const Ground& h : grounds_)
      if (h.require == g.require && h.forbid == g.forbid && h.derive == g.derive && h.action == g.action &&
          h.target == g.target && h.source == g.source)
        return;  // the same ground rule from another binding of an unconstrained variable
    if (static_cast<int>(grounds_.size()) >= core::kMaxRules)
      fail(r.line, "the rules ground to more than core's capacity kMaxRules = " + std::to_string(core::kMaxRules) + " rules");
    grounds_.push_back(std::move(g));
  }

  // Ground rules that need a derived fact no rule derives can never fire.
  void drop_unreachable() {
    bool changed = true;
    while (changed) {
      changed = false;
      FactSet made;
      for (const Ground& g : grounds_) made |= g.derive;
      for (std::size_t i = 0; i < grounds_.size(); ++i) {
        const bool dead = std::any_of(grounds_[i].needs_derived.begin(), grounds_[i].needs_derived.end(),
                                      [&](int f) { return !made.test(f); });
        if (dead) {
          grounds_.erase(grounds_.begin() + static_cast<std::ptrdiff_t>(i));
          changed = true;
          break;
        }
      }
    }
  }

  // Each conclusion's fact: the one derived fact of its class (of one individual, the task); a
  // conclusion no rule derives still gets a fact, never set.
  void conclusions() {
    for (int c = 0; c < core::kConclusionCount; ++c) {
      const std::string prefix = short_name(conclusion_class_[static_cast<std::size_t>(c)]) + "(";
      int fact = -1;
      FactSet made;
      for (const Ground& g : grounds_) made |= g.derive;
      for (const auto& [key, index] : derived_index_) {
        if (key.compare(0, prefix.size(), prefix) != 0 || !made.test(index)) continue;
        if (fact >= 0)
          fail(0, "the conclusion " + prefix.substr(0, prefix.size() - 1) + " is derived of two individuals (" +
                      derived_names_[fact] + ", " + key + "): the controller reads one fact of the task");
        fact = index;
      }
      if (fact < 0) fact = derived_fact(prefix + ")", 0);
      table_.conclusion_fact[static_cast<std::size_t>(c)] = static_cast<int16_t>(fact);
    }
  }

  int rule_line(const Ground& g) const { return o_.rules[static_cast<std::size_t>(g.source)].line; }

  // Producers before consumers (stable: file order otherwise); a cycle is an error.
  void order() {
    const std::size_t n = grounds_.size();
    if (static_cast<int>(n) > core::kMaxRules)
      fail(rule_line(grounds_[static_cast<std::size_t>(core::kMaxRules)]),
           "the rules ground to " + std::to_string(n) + " rules, more than core's capacity kMaxRules = " +
               std::to_string(core::kMaxRules));
    std::vector<std::vector<std::size_t>> after(n);
    std::vector<int> indegree(n, 0);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        if (a != b) {
          bool uses = false;
          for (int f : grounds_[b].needs_derived) uses = uses || grounds_[a].derive.test(f);
          if (uses) {
            after[a].push_back(b);
            ++indegree[b];
          }
        }
    std::vector<std::size_t> out;
    std::vector<bool> done(n, false);
    while (out.size() < n) {
      std::size_t pick = n;
      for (std::size_t i = 0; i < n && pick == n; ++i)
        if (!done[i] && indegree[i] == 0) pick = i;
      if (pick == n) {
        for (std::size_t i = 0; i < n; ++i)
          if (!done[i]) fail(rule_line(grounds_[i]), "rule " + grounds_[i].name + " depends on its own conclusions through a cycle of rules");
      }
      done[pick] = true;
      out.push_back(pick);
      for (std::size_t b : after[pick]) --indegree[b];
    }
    std::vector<Ground> sorted;
    for (std::size_t i : out) sorted.push_back(grounds_[i]);
    grounds_ = std::move(sorted);
  }

  // Two ground rules are exclusive when one needs a fact the other forbids, or both need
  // different members of a one-hot group (current action, next ring, target ring).
  static bool exclusive(const Ground& a, const Ground& b) {
    if (!a.require.disjoint(b.forbid) || !b.require.disjoint(a.forbid)) return true;
    const auto one_hot = [&](int base, int size) {
      int fa = -1, fb = -1;
      for (int i = 0; i < size; ++i) {
        if (a.require.test(base + i)) fa = i;
        if (b.require.test(base + i)) fb = i;
      }
      return fa >= 0 && fb >= 0 && fa != fb;
    };
    return one_hot(core::kFactCurrentAction, core::kMaxActions) || one_hot(core::kFactNextRing, core::kMaxRings) ||
           one_hot(core::kFactTargetRing, core::kMaxRings);
  }

  void conflicts() const {
    for (std::size_t i = 0; i < grounds_.size(); ++i)
      for (std::size_t j = i + 1; j < grounds_.size(); ++j) {
        const Ground& a = grounds_[i];
        const Ground& b = grounds_[j];
        if (a.action < 0 || b.action < 0) continue;
        if (a.action == b.action && a.target == b.target) continue;
        if (a.priority != b.priority || exclusive(a, b)) continue;
        fail(rule_line(b), "rules " + a.name + " (line " + std::to_string(rule_line(a)) + ") and " + b.name +
                               " can fire together with different decisions and the same priority " +
                               std::to_string(a.priority) + ": give one a higher surgautoPriority");
      }
  }

  CompiledKnowledge emit() {
    CompiledKnowledge k;
    k.table = table_;
    k.thresholds = thresholds_;
    k.table.ring_count = static_cast<int32_t>(rings_.size());
    k.table.rule_count = static_cast<int32_t>(grounds_.size());
    k.table.fact_count = core::kFirstDerivedFact + static_cast<int32_t>(derived_index_.size());
    for (std::size_t i = 0; i < grounds_.size(); ++i) {
      const Ground& g = grounds_[i];
      core::CompiledRule& c = k.table.rules[i];
      c.require = g.require;
      c.forbid = g.forbid;
      c.derive = g.derive;
      c.action = static_cast<int8_t>(g.action);
      c.target_ring = static_cast<int8_t>(g.target);
      c.priority = static_cast<int16_t>(g.priority);
      c.source = static_cast<int16_t>(g.source);
      k.rule_names.push_back(g.name);
      k.rule_comments.push_back(o_.rules[static_cast<std::size_t>(g.source)].comment);
      k.rule_lines.push_back(o_.rules[static_cast<std::size_t>(g.source)].line);
    }
    for (const std::string& r : rings_) k.ring_names.push_back(short_name(r));
    for (const std::string& r : rings_) {  // the ring's colour: the object of the data:colour property
      std::string colour;
      for (const auto& l : links_)
        if (!colour_prop_.empty() && std::get<0>(l) == colour_prop_ && std::get<1>(l) == r) colour = short_name(std::get<2>(l));
      k.ring_colours.push_back(colour);
    }
    for (const std::string& p : pegs_) {
      k.peg_names.push_back(short_name(p));
      std::string colour;  // the peg's colour, as for a ring
      for (const auto& l : links_)
        if (!colour_prop_.empty() && std::get<0>(l) == colour_prop_ && std::get<1>(l) == p) colour = short_name(std::get<2>(l));
      k.peg_colours.push_back(colour);
    }
    for (const std::string& a : actions_) {
      k.action_individuals.push_back(short_name(a));
      const auto c = action_class_.find(a);
      k.action_names.push_back(c != action_class_.end() ? c->second : short_name(a));
    }
    k.gesture_names = gestures_;
    k.fact_names.assign(static_cast<std::size_t>(k.table.fact_count), "");
    const auto put = [&](int f, const std::string& s) { k.fact_names[static_cast<std::size_t>(f)] = s; };
    for (const ObservedRole& r : kObservedRoles) {
      if (r.kind == Observed::kScalar) put(r.fact, r.name);
      else if (r.kind == Observed::kCurrentAction)
        for (std::size_t a = 0; a < k.action_individuals.size(); ++a)
          put(r.fact + static_cast<int>(a), std::string(r.name) + "(" + k.action_individuals[a] + ")");
      else
        for (std::size_t i = 0; i < rings_.size(); ++i) put(r.fact + static_cast<int>(i), std::string(r.name) + "(" + k.ring_names[i] + ")");
    }
    for (const auto& [f, name] : derived_names_) put(f, name);
    k.metrics = o_.metrics;
    k.ground_rules = k.table.rule_count;
    if (core::validate(k.table) != core::Status::kOk) fail(0, "internal error: the compiled table does not validate");
    return k;
  }

  const Ontology& o_;
  std::map<std::string, Role> role_;
  std::map<std::string, const ObservedRole*> observed_;
  std::map<std::string, std::vector<std::pair<const ObservedRole*, bool>>> observed_class_;
  core::FactThresholds thresholds_{};
  std::string opens_gripper_prop_, target_peg_prop_, colour_prop_, max_attempts_prop_, max_looks_prop_, max_pushes_prop_;
  std::array<std::string, core::kMaxStages> stage_peg_prop_{};
  std::array<std::string, core::kConclusionCount> conclusion_class_{};  ///< by core::Conclusion  ///< data:target_peg:N, by stage (0 unused)
  std::string motion_prop_, gesture_prop_, radius_prop_;
  std::map<std::string, std::set<std::string>> supers_, super_props_;
  std::map<std::string, std::set<std::string>> types_;
  std::set<std::tuple<std::string, std::string, std::string>> links_, values_;
  std::map<std::string, int> ring_, peg_, action_;
  std::vector<std::string> rings_, pegs_;
  std::vector<int> ring_line_;
  std::vector<std::string> actions_;  ///< action individuals by index
  std::vector<int> action_line_;
  std::map<std::string, std::string> action_class_;
  std::vector<std::string> gestures_;
  std::set<std::string> derived_;
  std::map<std::string, int> derived_index_;
  std::map<int, std::string> derived_names_;
  std::vector<Ground> grounds_;
  core::RuleTable table_{};
  long long grounding_steps_ = 0;
};

}  // namespace

CompiledKnowledge compile_rules(const Ontology& ontology) { return Compiler(ontology).run(); }

CompiledKnowledge load_knowledge(const std::string& path) { return compile_rules(read_ontology_file(path)); }

const std::string& action_name(const CompiledKnowledge& k, core::ActionId a) {
  static const std::string unknown = "?";
  return a >= 0 && static_cast<std::size_t>(a) < k.action_names.size() ? k.action_names[static_cast<std::size_t>(a)] : unknown;
}

int action_index(const CompiledKnowledge& k, const std::string& name) {
  for (std::size_t i = 0; i < k.action_names.size(); ++i)
    if (k.action_names[i] == name || k.action_individuals[i] == name) return static_cast<int>(i);
  return -1;
}

int ring_index(const CompiledKnowledge& k, const std::string& name) {
  for (std::size_t i = 0; i < k.ring_names.size(); ++i)
    if (k.ring_names[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace surgauto::knowledge
