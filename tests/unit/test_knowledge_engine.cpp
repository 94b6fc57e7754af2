// Placeholder, replaced below.
#include <gtest/gtest.h>
#include "surgauto/knowledge/rule_compiler.hpp"
TEST(KnowledgeEngine, Loads) {
  const auto k = surgauto::knowledge::load_knowledge(SURGAUTO_FIXTURES_DIR "/ontology/peg_and_ring.owx");
  for (int i = 0; i < k.table.rule_count; ++i) std::printf("%2d %s a=%d t=%d p=%d\n", i, k.rule_names[i].c_str(), k.table.rules[i].action, k.table.rules[i].target_ring, k.table.rules[i].priority);
  for (std::size_t i = 0; i < k.fact_names.size(); ++i) if (!k.fact_names[i].empty()) std::printf("f%zu %s\n", i, k.fact_names[i].c_str());
}
