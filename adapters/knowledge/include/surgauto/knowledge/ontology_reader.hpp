#pragma once
// Reads an OWL 2 ontology in the OWL/XML serialization (the .owx files Protege writes) with
// tinyxml2. Throws surgauto::io::InputError ("file:line: what was expected") for a file that is
// not OWL/XML, an unknown axiom or atom, a SWRL built-in, an undeclared entity, a head variable
// the body does not bind, or an owl:imports (not resolved here).
#include <string>

#include "surgauto/knowledge/ontology.hpp"

namespace surgauto::knowledge {

/// Reads and checks the file at `path`.
Ontology read_ontology_file(const std::string& path);

/// Reads and checks OWL/XML text; `name` stands for the file in messages.
Ontology read_ontology_text(const std::string& text, const std::string& name);

}  // namespace surgauto::knowledge
