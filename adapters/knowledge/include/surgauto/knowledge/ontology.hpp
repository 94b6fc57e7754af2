#pragma once
// The parts of an OWL 2 ontology (OWL/XML serialization) that the rule compiler uses, as read by
// read_ontology(): declared entities, the named class hierarchy, the assertions about named
// individuals, annotation assertions, and the SWRL rules (DLSafeRule). Full IRIs throughout;
// every element keeps the line it came from, so later errors can name it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace surgauto::knowledge {

enum class EntityKind { kClass, kObjectProperty, kDataProperty, kAnnotationProperty, kIndividual, kDatatype };

/// "class", "object property", ... for messages.
const char* entity_kind_name(EntityKind k) noexcept;

struct Entity {
  EntityKind kind = EntityKind::kClass;
  std::string iri;
  int line = 0;
};

/// A rule argument: a variable (SWRL Variable) or a named individual.
struct Term {
  bool variable = false;
  std::string iri;
};

enum class AtomKind { kClass, kObjectProperty, kDataProperty };

/// One SWRL atom. Data atoms compare a variable or individual with a literal (value, datatype).
struct Atom {
  AtomKind kind = AtomKind::kClass;
  std::string predicate;  ///< class or property IRI
  Term subject;
  Term object;            ///< object property atoms only
  std::string literal;    ///< data property atoms only: lexical value
  std::string datatype;   ///< data property atoms only: datatype IRI
  int line = 0;
};

struct Rule {
  std::string label;    ///< rdfs:label (its name in explanations); "rule-<n>" when missing
  std::string comment;  ///< rdfs:comment (its explanation in words)
  bool has_priority = false;
  int priority = 0;     ///< annotation surgautoPriority
  std::vector<Atom> body;
  std::vector<Atom> head;
  int line = 0;
};

struct ClassAssertion { std::string cls, individual; int line = 0; };
struct ObjectAssertion { std::string property, subject, object; int line = 0; };
struct DataAssertion { std::string property, subject, literal, datatype; int line = 0; };
struct AnnotationAssertion { std::string property, subject, value; int line = 0; };
struct SubClass { std::string sub, super; int line = 0; };
struct SubProperty { std::string sub, super; int line = 0; };

/// A class defined as a numeric interval of one data property, the form the comparisons of the
/// rules take:  C == [B and] (P some xsd:double[facet value, ...]).
struct Facet {
  std::string name;  ///< minInclusive, minExclusive, maxInclusive or maxExclusive
  double value = 0.0;
};
struct DataRangeClass {
  std::string cls, base, property, datatype;  ///< base is "" when there is no intersection
  std::vector<Facet> facets;
  int line = 0;
};

/// Counts for `surgauto rules --check` (as Protege's metrics count them).
struct OntologyMetrics {
  int classes = 0;
  int object_properties = 0;
  int data_properties = 0;
  int annotation_properties = 0;
  int individuals = 0;
  int logical_axioms = 0;  ///< every axiom except declarations and annotation axioms, rules included
  int rules = 0;
};

struct Ontology {
  std::string file;  ///< where it was read from (for messages)
  std::string iri;   ///< ontologyIRI
  std::map<std::string, Entity> entities;   ///< declared entities by IRI
  std::vector<std::string> individual_order;  ///< declared individuals in file order
  std::vector<SubClass> subclasses;          ///< SubClassOf between two named classes
  std::vector<SubProperty> subproperties;    ///< SubObjectPropertyOf between named properties
  std::vector<ClassAssertion> class_assertions;      ///< in file order
  std::vector<ObjectAssertion> object_assertions;
  std::vector<DataAssertion> data_assertions;
  std::vector<AnnotationAssertion> annotation_assertions;
  std::vector<DataRangeClass> data_range_classes;
  std::vector<Rule> rules;
  OntologyMetrics metrics;
};

/// The part of an IRI after '#' (or after the last '/'): the name shown to people.
std::string short_name(const std::string& iri);

}  // namespace surgauto::knowledge
