// Tasks are data: every folder under fixtures/tasks/ is a complete task (an ontology that compiles,
// a DMP for every gesture its actions name), and the generic sources (the core and the adapters
// that carry no task knowledge: knowledge, config, session, io) name no task: none of its actions,
// action individuals, gestures, rings, pegs or its folder name, in code (comments may discuss a
// task; what the program does may not depend on one by name).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "surgauto/config/controller_files.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/io/dmp_json.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"
#include "surgauto/scene/board.hpp"

using namespace surgauto;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> task_folders() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks"))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The text with its C++ comments blanked (newlines kept, so line numbers hold); string and
/// character literals are kept as they are.
std::string code_only(const std::string& t) {
  std::string o = t;
  enum { kCode, kLine, kBlock, kString, kChar } st = kCode;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i], n = i + 1 < t.size() ? t[i + 1] : '\0';
    switch (st) {
      case kCode:
        if (c == '/' && n == '/') st = kLine, o[i] = ' ';
        else if (c == '/' && n == '*') st = kBlock, o[i] = ' ';
        else if (c == '"') st = kString;
        else if (c == '\'') st = kChar;
        break;
      case kLine:
        if (c == '\n') st = kCode;
        else o[i] = ' ';
        break;
      case kBlock:
        if (c == '*' && n == '/') o[i] = o[i + 1] = ' ', ++i, st = kCode;
        else if (c != '\n') o[i] = ' ';
        break;
      case kString:
      case kChar:
        if (c == '\\') ++i;
        else if ((st == kString && c == '"') || (st == kChar && c == '\'')) st = kCode;
        break;
    }
  }
  return o;
}

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// Every whole-identifier occurrence of a name in the text: "line: name".
std::vector<std::string> occurrences(const std::string& text, const std::set<std::string>& names) {
  std::vector<std::string> hits;
  for (const std::string& n : names) {
    for (std::size_t at = text.find(n); at != std::string::npos; at = text.find(n, at + 1)) {
      const bool left = at == 0 || !ident_char(text[at - 1]);
      const bool right = at + n.size() >= text.size() || !ident_char(text[at + n.size()]);
      if (!left || !right) continue;
      const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
      hits.push_back(std::to_string(line) + ": " + n);
    }
  }
  return hits;
}

/// The names a task's ontology gives its actions, gestures, rings and pegs, and its folder's name.
std::set<std::string> task_names(const fs::path& folder) {
  const auto k = knowledge::load_knowledge((folder / "ontology.owx").string());
  std::set<std::string> n{folder.filename().string()};
  for (const auto* v : {&k.action_names, &k.action_individuals, &k.gesture_names, &k.ring_names, &k.peg_names})
    n.insert(v->begin(), v->end());
  return n;
}

}  // namespace

TEST(TaskFolders, EveryTaskFolderConfiguresAController) {
  const std::vector<fs::path> tasks = task_folders();
  ASSERT_FALSE(tasks.empty());
  for (const fs::path& t : tasks) {
    SCOPED_TRACE(t.string());
    // The ontology and a DMP for each gesture it names, read as the harness reads them.
    const config::ControllerTexts texts = config::read_controller_texts((t / "ontology.owx").string(), (t / "dmps").string());
    const auto k = knowledge::load_knowledge((t / "ontology.owx").string());
    EXPECT_EQ(texts.gestures.size(), k.gesture_names.size());
    // With the settings its board gives (every task ships one in scenes/).
    std::vector<fs::path> scenes;
    if (fs::is_directory(t / "scenes"))
      for (const auto& e : fs::directory_iterator(t / "scenes"))
        if (e.path().extension() == ".yaml") scenes.push_back(e.path());
    std::sort(scenes.begin(), scenes.end());
    ASSERT_FALSE(scenes.empty()) << "a task ships a board in scenes/";
    const core::ControllerSettings s =
        config::settings_for_board(k, scene::load_board(scenes.front().string()), {}, scenes.front().string());
    EXPECT_EQ(s.task.ring_count, k.table.ring_count);
    EXPECT_EQ(s.task.stage_count, k.table.stage_count);
    const core::ControllerConfig c = config::config_from_texts(texts, s);
    core::Controller controller;
    EXPECT_EQ(controller.configure(c), core::Status::kOk) << controller.config_error().field << ": " << controller.config_error().reason;
    EXPECT_TRUE(fs::is_directory(t / "scenarios")) << "a task ships scenarios";
  }
}

TEST(TaskFolders, AGestureWithoutItsDmpIsNamedInTheMessage) {
  const fs::path t = task_folders().front();
  config::ControllerTexts texts = config::read_controller_texts((t / "ontology.owx").string(), (t / "dmps").string());
  ASSERT_FALSE(texts.gestures.empty());
  const std::string missing = texts.gestures.begin()->first;
  texts.gestures.erase(texts.gestures.begin());
  try {
    (void)config::config_from_texts(texts, core::ControllerSettings{});
    FAIL() << "a missing gesture was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("the ontology's gesture '" + missing + "' has no DMP"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)config::read_controller_texts((t / "ontology.owx").string(), (t / "no-such-dir").string()), std::exception);
}

TEST(TaskFolders, TheScannerFindsANameInCodeAndNotInComments) {
  // The check below can fail: a name in code is found, on its line; in a comment it is not, nor
  // inside a longer identifier.
  const std::set<std::string> n{"MoveAndGrasp", "peg_and_ring"};
  const std::string text = "int a; // MoveAndGrasp\n/* peg_and_ring\n */ const char* s = \"MoveAndGrasp\";\nint MoveAndGraspX;\n";
  EXPECT_EQ(occurrences(code_only(text), n), std::vector<std::string>{"3: MoveAndGrasp"});
  EXPECT_EQ(occurrences(code_only("x = 'a'; y(peg_and_ring);"), n), std::vector<std::string>{"1: peg_and_ring"});
}

TEST(TaskFolders, GenericSourcesNameNoTask) {
  std::set<std::string> names;
  for (const fs::path& t : task_folders()) {
    const std::set<std::string> n = task_names(t);
    names.insert(n.begin(), n.end());
  }
  ASSERT_GT(names.size(), 10u);
  const std::string src = SURGAUTO_SOURCE_DIR;
  std::vector<std::string> found;
  int files = 0;
  for (const char* dir : {"core", "adapters/knowledge", "adapters/config", "adapters/session", "adapters/io"}) {
    for (const auto& e : fs::recursive_directory_iterator(src + "/" + dir)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".hpp" && ext != ".cpp" && e.path().filename() != "CMakeLists.txt")) continue;
      ++files;
      for (const std::string& h : occurrences(code_only(slurp(e.path())), names))
        found.push_back(fs::relative(e.path(), src).string() + ":" + h);
    }
  }
  EXPECT_GT(files, 40);
  std::string list;
  for (const std::string& f : found) list += "\n  " + f;
  EXPECT_TRUE(found.empty()) << "task names in generic sources:" << list;
}
