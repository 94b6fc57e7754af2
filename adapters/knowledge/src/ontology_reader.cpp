// OWL/XML reader (ontology_reader.hpp). tinyxml2 gives the line of every element.
#include "surgauto/knowledge/ontology_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <tinyxml2.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"

namespace surgauto::knowledge {

const char* entity_kind_name(EntityKind k) noexcept {
  switch (k) {
    case EntityKind::kClass: return "class";
    case EntityKind::kObjectProperty: return "object property";
    case EntityKind::kDataProperty: return "data property";
    case EntityKind::kAnnotationProperty: return "annotation property";
    case EntityKind::kIndividual: return "named individual";
    case EntityKind::kDatatype: return "datatype";
  }
  return "entity";
}

std::string short_name(const std::string& iri) {
  const auto hash = iri.rfind('#');
  if (hash != std::string::npos && hash + 1 < iri.size()) return iri.substr(hash + 1);
  const auto slash = iri.rfind('/');
  if (slash != std::string::npos && slash + 1 < iri.size()) return iri.substr(slash + 1);
  return iri;
}

namespace {

constexpr const char* kOwlNs = "http://www.w3.org/2002/07/owl#";
constexpr const char* kRdfsNs = "http://www.w3.org/2000/01/rdf-schema#";
constexpr const char* kXsdNs = "http://www.w3.org/2001/XMLSchema#";
constexpr const char* kRdfNs = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";

using tinyxml2::XMLElement;

// Axioms the reader accepts (OWL 2 structural spec, OWL/XML names). Anything else is rejected.
const std::set<std::string>& known_axioms() {
  static const std::set<std::string> k = {
      "SubClassOf", "EquivalentClasses", "DisjointClasses", "DisjointUnion",
      "SubObjectPropertyOf", "EquivalentObjectProperties", "DisjointObjectProperties",
      "InverseObjectProperties", "ObjectPropertyDomain", "ObjectPropertyRange",
      "FunctionalObjectProperty", "InverseFunctionalObjectProperty", "ReflexiveObjectProperty",
      "IrreflexiveObjectProperty", "SymmetricObjectProperty", "AsymmetricObjectProperty",
      "TransitiveObjectProperty", "SubDataPropertyOf", "EquivalentDataProperties",
      "DisjointDataProperties", "DataPropertyDomain", "DataPropertyRange", "FunctionalDataProperty",
      "DatatypeDefinition", "HasKey", "SameIndividual", "DifferentIndividuals", "ClassAssertion",
      "ObjectPropertyAssertion", "NegativeObjectPropertyAssertion", "DataPropertyAssertion",
      "NegativeDataPropertyAssertion", "DLSafeRule"};
  return k;
}
const std::set<std::string>& annotation_axioms() {
  static const std::set<std::string> k = {"AnnotationAssertion", "SubAnnotationPropertyOf",
                                          "AnnotationPropertyDomain", "AnnotationPropertyRange"};
  return k;
}

class Reader {
 public:
  Reader(std::string name) : name_(std::move(name)) { out_.file = name_; }

  Ontology run(const std::string& text) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
      fail(doc.ErrorLineNum(), std::string("not well-formed XML (") + doc.ErrorName() + ")");
    const XMLElement* root = doc.RootElement();
    if (root == nullptr) fail(1, "not OWL/XML: no root element");
    // The root must be owl:Ontology, in the default namespace or with a prefix bound to OWL.
    const std::string rname = root->Name();
    const auto colon = rname.find(':');
    if (colon != std::string::npos) {
      prefix_ = rname.substr(0, colon + 1);
      const char* ns = root->Attribute(("xmlns:" + rname.substr(0, colon)).c_str());
      if (ns == nullptr || std::string(ns) != kOwlNs)
        fail(root->GetLineNum(), "not OWL/XML: root element " + rname + " is not in the OWL namespace");
    } else {
      const char* ns = root->Attribute("xmlns");
      if (ns == nullptr || std::string(ns) != kOwlNs)
        fail(root->GetLineNum(), "not OWL/XML: root element <" + rname + "> without xmlns=\"" + kOwlNs + "\"");
    }
    if (local(root) != "Ontology") fail(root->GetLineNum(), "not OWL/XML: root element is <" + rname + ">, expected <Ontology>");
    const char* oiri = root->Attribute("ontologyIRI");
    out_.iri = oiri ? oiri : "";
    const char* xbase = root->Attribute("xml:base");
    base_ = xbase ? xbase : out_.iri;
    prefixes_ = {{"owl", kOwlNs}, {"rdfs", kRdfsNs}, {"xsd", kXsdNs}, {"rdf", kRdfNs}};

    // Pass 1: prefixes and declarations (declarations may come after their use).
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = local(e);
      if (n == "Prefix") {
        const char* p = e->Attribute("name");
        const char* i = e->Attribute("IRI");
        if (p == nullptr || i == nullptr) fail(e->GetLineNum(), "<Prefix> needs name and IRI");
        prefixes_[p] = i;
      }
    }
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement())
      if (local(e) == "Declaration") declaration(e);
    // Pass 2: everything else.
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string n = local(e);
      if (n == "Prefix" || n == "Declaration" || n == "Annotation") continue;
      if (n == "Import") fail(e->GetLineNum(), "owl:imports is not supported: merge the imported ontology into this file");
      if (annotation_axioms().count(n)) {
        check_entities(e);
        if (n == "AnnotationAssertion") annotation_assertion(e);
        continue;
      }
      if (!known_axioms().count(n)) fail(e->GetLineNum(), "unknown OWL/XML element <" + n + ">");
      check_entities(e);
      ++out_.metrics.logical_axioms;
      if (n == "SubClassOf") subclass(e);
      else if (n == "SubObjectPropertyOf") subproperty(e);
      else if (n == "ClassAssertion") class_assertion(e);
      else if (n == "ObjectPropertyAssertion") object_assertion(e);
      else if (n == "DataPropertyAssertion") data_assertion(e);
      else if (n == "DLSafeRule") rule(e);
      else if (n == "EquivalentClasses") equivalent(e);
    }
    out_.metrics.rules = static_cast<int>(out_.rules.size());
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const { throw io::InputError(name_, line, 0, what); }

  std::string local(const XMLElement* e) const {
    std::string n = e->Name();
    if (!prefix_.empty() && n.compare(0, prefix_.size(), prefix_) == 0) return n.substr(prefix_.size());
    return n;
  }

  std::string resolve(const std::string& iri) const {
    if (iri.find("://") != std::string::npos || iri.compare(0, 4, "urn:") == 0) return iri;
    if (!iri.empty() && iri[0] == '#') return base_ + iri;
    const auto slash = base_.rfind('/');
    return (slash == std::string::npos ? base_ : base_.substr(0, slash + 1)) + iri;
  }
  std::string expand(const std::string& abbreviated, int line) const {
    const auto colon = abbreviated.find(':');
    if (colon == std::string::npos) fail(line, "abbreviated IRI '" + abbreviated + "' has no prefix");
    const auto p = prefixes_.find(abbreviated.substr(0, colon));
    if (p == prefixes_.end()) fail(line, "unknown prefix in '" + abbreviated + "'");
    return p->second + abbreviated.substr(colon + 1);
  }
  // The IRI of an entity element (attribute IRI or abbreviatedIRI).
  std::string iri_of(const XMLElement* e) const {
    if (const char* i = e->Attribute("IRI")) return resolve(i);
    if (const char* a = e->Attribute("abbreviatedIRI")) return expand(a, e->GetLineNum());
    fail(e->GetLineNum(), "<" + local(e) + "> needs an IRI or abbreviatedIRI attribute");
  }
  // The IRI in an <IRI> or <AbbreviatedIRI> element (annotation subjects).
  std::string iri_text(const XMLElement* e) const {
    const char* t = e->GetText();
    if (t == nullptr) fail(e->GetLineNum(), "empty <" + local(e) + ">");
    return local(e) == "IRI" ? resolve(t) : expand(t, e->GetLineNum());
  }

  static bool entity_element(const std::string& n, EntityKind& kind) {
    if (n == "Class") kind = EntityKind::kClass;
    else if (n == "ObjectProperty") kind = EntityKind::kObjectProperty;
    else if (n == "DataProperty") kind = EntityKind::kDataProperty;
    else if (n == "AnnotationProperty") kind = EntityKind::kAnnotationProperty;
    else if (n == "NamedIndividual") kind = EntityKind::kIndividual;
    else if (n == "Datatype") kind = EntityKind::kDatatype;
    else return false;
    return true;
  }

  void declaration(const XMLElement* d) {
    const XMLElement* e = d->FirstChildElement();
    EntityKind kind;
    if (e == nullptr || !entity_element(local(e), kind)) fail(d->GetLineNum(), "<Declaration> needs one entity");
    const std::string iri = iri_of(e);
    auto [it, fresh] = out_.entities.emplace(iri, Entity{kind, iri, d->GetLineNum()});
    if (!fresh) {
      if (it->second.kind != kind)
        fail(d->GetLineNum(), short_name(iri) + " declared both as " + entity_kind_name(it->second.kind) +
                                  " and as " + entity_kind_name(kind));
      return;
    }
    switch (kind) {
      case EntityKind::kClass: ++out_.metrics.classes; break;
      case EntityKind::kObjectProperty: ++out_.metrics.object_properties; break;
      case EntityKind::kDataProperty: ++out_.metrics.data_properties; break;
      case EntityKind::kAnnotationProperty: ++out_.metrics.annotation_properties; break;
      case EntityKind::kIndividual:
        ++out_.metrics.individuals;
        out_.individual_order.push_back(iri);
        break;
      case EntityKind::kDatatype: break;
    }
  }

  bool builtin(const std::string& iri, EntityKind kind) const {
    if (kind == EntityKind::kClass) return iri == std::string(kOwlNs) + "Thing" || iri == std::string(kOwlNs) + "Nothing";
    if (kind == EntityKind::kDatatype)
      return iri.compare(0, std::string(kXsdNs).size(), kXsdNs) == 0 || iri == std::string(kRdfNs) + "PlainLiteral" ||
             iri == std::string(kRdfsNs) + "Literal" || iri == std::string(kRdfNs) + "langString";
    if (kind == EntityKind::kAnnotationProperty)
      return iri.compare(0, std::string(kRdfsNs).size(), kRdfsNs) == 0 || iri.compare(0, std::string(kOwlNs).size(), kOwlNs) == 0;
    if (kind == EntityKind::kObjectProperty) return iri == std::string(kOwlNs) + "topObjectProperty" || iri == std::string(kOwlNs) + "bottomObjectProperty";
    if (kind == EntityKind::kDataProperty) return iri == std::string(kOwlNs) + "topDataProperty" || iri == std::string(kOwlNs) + "bottomDataProperty";
    return false;
  }

  // Every entity used inside an axiom must be declared, with the kind it is used as.
  void check_entities(const XMLElement* e) const {
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      EntityKind kind;
      const std::string n = local(c);
      if (entity_element(n, kind)) {
        const std::string iri = iri_of(c);
        if (builtin(iri, kind)) continue;
        const auto it = out_.entities.find(iri);
        if (it == out_.entities.end())
          fail(c->GetLineNum(), "undeclared " + std::string(entity_kind_name(kind)) + " " + short_name(iri) + " (add a <Declaration>)");
        if (it->second.kind != kind)
          fail(c->GetLineNum(), short_name(iri) + " is declared as " + entity_kind_name(it->second.kind) + ", used as " +
                                    entity_kind_name(kind));
      } else if (n != "Literal" && n != "Variable" && n != "IRI" && n != "AbbreviatedIRI" && n != "AnonymousIndividual") {
        check_entities(c);
      }
    }
  }

  const XMLElement* child(const XMLElement* e, int index) const {
    const XMLElement* c = e->FirstChildElement();
    for (int i = 0; c && i < index; ++i) c = c->NextSiblingElement();
    while (c && local(c) == "Annotation") c = c->NextSiblingElement();  // leading axiom annotations
    return c;
  }
  // Children without axiom annotations.
  std::vector<const XMLElement*> operands(const XMLElement* e) const {
    std::vector<const XMLElement*> v;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      if (local(c) != "Annotation") v.push_back(c);
    return v;
  }

  void subclass(const XMLElement* e) {
    const auto v = operands(e);
    if (v.size() != 2) fail(e->GetLineNum(), "<SubClassOf> needs two class expressions");
    if (local(v[0]) == "Class" && local(v[1]) == "Class")
      out_.subclasses.push_back({iri_of(v[0]), iri_of(v[1]), e->GetLineNum()});
  }
  // EquivalentClasses(C, [ObjectIntersectionOf(B,] DataSomeValuesFrom(P, DatatypeRestriction(...))[)]).
  void equivalent(const XMLElement* e) {
    const auto v = operands(e);
    if (v.size() != 2 || local(v[0]) != "Class") return;
    DataRangeClass d;
    d.cls = iri_of(v[0]);
    d.line = e->GetLineNum();
    const XMLElement* some = v[1];
    if (local(some) == "ObjectIntersectionOf") {
      const auto parts = operands(some);
      if (parts.size() != 2 || local(parts[0]) != "Class" || local(parts[1]) != "DataSomeValuesFrom") return;
      d.base = iri_of(parts[0]);
      some = parts[1];
    }
    if (local(some) != "DataSomeValuesFrom") return;
    const auto sv = operands(some);
    if (sv.size() != 2 || local(sv[0]) != "DataProperty" || local(sv[1]) != "DatatypeRestriction") return;
    d.property = iri_of(sv[0]);
    const auto rv = operands(sv[1]);
    if (rv.empty() || local(rv[0]) != "Datatype") fail(sv[1]->GetLineNum(), "<DatatypeRestriction> needs a <Datatype>");
    d.datatype = iri_of(rv[0]);
    for (std::size_t i = 1; i < rv.size(); ++i) {
      const XMLElement* f = rv[i];
      const char* facet = f->Attribute("facet");
      const XMLElement* lit = f->FirstChildElement();
      if (local(f) != "FacetRestriction" || facet == nullptr || lit == nullptr || local(lit) != "Literal")
        fail(f->GetLineNum(), "<FacetRestriction facet=...> with a <Literal> expected");
      const char* text = lit->GetText();
      char* end = nullptr;
      const double value = text ? std::strtod(text, &end) : 0.0;
      if (text == nullptr || end == text || *end != '\0' || !std::isfinite(value))
        fail(lit->GetLineNum(), std::string("facet value '") + (text ? text : "") + "' is not a finite number");
      d.facets.push_back({short_name(resolve(facet)), value});
    }
    out_.data_range_classes.push_back(d);
  }
  void subproperty(const XMLElement* e) {
    const auto v = operands(e);
    if (v.size() != 2) fail(e->GetLineNum(), "<SubObjectPropertyOf> needs two properties");
    if (local(v[0]) == "ObjectProperty" && local(v[1]) == "ObjectProperty")
      out_.subproperties.push_back({iri_of(v[0]), iri_of(v[1]), e->GetLineNum()});
  }
  void class_assertion(const XMLElement* e) {
    const auto v = operands(e);
    if (v.size() != 2) fail(e->GetLineNum(), "<ClassAssertion> needs a class and an individual");
    if (local(v[0]) == "Class" && local(v[1]) == "NamedIndividual")
      out_.class_assertions.push_back({iri_of(v[0]), iri_of(v[1]), e->GetLineNum()});
  }
  void object_assertion(const XMLElement* e) {
    const auto v = operands(e);
    if (v.size() != 3) fail(e->GetLineNum(), "<ObjectPropertyAssertion> needs a property and two individuals");
    if (local(v[0]) == "ObjectProperty" && local(v[1]) == "NamedIndividual" && local(v[2]) == "NamedIndividual")
      out_.object_assertions.push_back({iri_of(v[0]), iri_of(v[1]), iri_of(v[2]), e->GetLineNum()});
  }
  void literal(const XMLElement* l, std::string& value, std::string& type) const {
    const char* t = l->GetText();
    value = t ? t : "";
    const char* dt = l->Attribute("datatypeIRI");
    type = dt ? resolve(dt) : std::string(kRdfNs) + "PlainLiteral";
  }
  void data_assertion(const XMLElement* e) {
    const auto v = operands(e);
    if (v.size() != 3 || local(v[0]) != "DataProperty" || local(v[2]) != "Literal")
      fail(e->GetLineNum(), "<DataPropertyAssertion> needs a data property, an individual and a literal");
    if (local(v[1]) != "NamedIndividual") return;
    DataAssertion d{iri_of(v[0]), iri_of(v[1]), "", "", e->GetLineNum()};
    literal(v[2], d.literal, d.datatype);
    out_.data_assertions.push_back(d);
  }
  void annotation_assertion(const XMLElement* e) {
    const auto v = operands(e);
    if (v.size() != 3 || local(v[0]) != "AnnotationProperty")
      fail(e->GetLineNum(), "<AnnotationAssertion> needs a property, a subject and a value");
    const std::string s = local(v[1]);
    if (s != "IRI" && s != "AbbreviatedIRI") return;  // anonymous subjects: not used
    AnnotationAssertion a{iri_of(v[0]), iri_text(v[1]), "", e->GetLineNum()};
    if (local(v[2]) == "Literal") {
      const char* t = v[2]->GetText();
      a.value = t ? t : "";
    } else if (local(v[2]) == "IRI" || local(v[2]) == "AbbreviatedIRI") {
      a.value = iri_text(v[2]);
    }
    out_.annotation_assertions.push_back(a);
  }

  Term term(const XMLElement* e) const {
    const std::string n = local(e);
    if (n == "Variable") return Term{true, iri_of(e)};
    if (n == "NamedIndividual") return Term{false, iri_of(e)};
    fail(e->GetLineNum(), "a rule argument must be a <Variable> or a <NamedIndividual>, found <" + n + ">");
  }

  Atom atom(const XMLElement* e) const {
    const std::string n = local(e);
    const int line = e->GetLineNum();
    if (n == "BuiltInAtom")
      fail(line, "SWRL built-in atoms are not allowed (reasoners such as Konclude ignore them): "
                 "write comparisons as datatype restrictions or observed facts");
    const auto v = operands(e);
    Atom a;
    a.line = line;
    if (n == "ClassAtom") {
      if (v.size() != 2) fail(line, "<ClassAtom> needs a class and one argument");
      if (local(v[0]) != "Class") fail(line, "<ClassAtom> with a class expression is not supported: name the class");
      a.kind = AtomKind::kClass;
      a.predicate = iri_of(v[0]);
      a.subject = term(v[1]);
    } else if (n == "ObjectPropertyAtom") {
      if (v.size() != 3 || local(v[0]) != "ObjectProperty")
        fail(line, "<ObjectPropertyAtom> needs a named object property and two arguments");
      a.kind = AtomKind::kObjectProperty;
      a.predicate = iri_of(v[0]);
      a.subject = term(v[1]);
      a.object = term(v[2]);
    } else if (n == "DataPropertyAtom") {
      if (v.size() != 3 || local(v[0]) != "DataProperty")
        fail(line, "<DataPropertyAtom> needs a named data property and two arguments");
      a.kind = AtomKind::kDataProperty;
      a.predicate = iri_of(v[0]);
      a.subject = term(v[1]);
      if (local(v[2]) != "Literal") fail(line, "<DataPropertyAtom> must compare with a <Literal> (a data variable is not supported)");
      literal(v[2], a.literal, a.datatype);
    } else {
      fail(line, "unknown SWRL atom <" + n + "> (supported: ClassAtom, ObjectPropertyAtom, DataPropertyAtom)");
    }
    return a;
  }

  void rule(const XMLElement* e) {
    Rule r;
    r.line = e->GetLineNum();
    const XMLElement* body = nullptr;
    const XMLElement* head = nullptr;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = local(c);
      if (n == "Annotation") {
        rule_annotation(c, r);
      } else if (n == "Body") {
        if (body) fail(c->GetLineNum(), "a DLSafeRule has two <Body> elements");
        body = c;
      } else if (n == "Head") {
        if (head) fail(c->GetLineNum(), "a DLSafeRule has two <Head> elements");
        head = c;
      } else {
        fail(c->GetLineNum(), "unexpected <" + n + "> in a DLSafeRule (expected Body and Head)");
      }
    }
    if (!body || !head) fail(r.line, "a DLSafeRule needs a <Body> and a <Head>");
    for (const XMLElement* c = body->FirstChildElement(); c; c = c->NextSiblingElement()) r.body.push_back(atom(c));
    for (const XMLElement* c = head->FirstChildElement(); c; c = c->NextSiblingElement()) r.head.push_back(atom(c));
    if (r.head.empty()) fail(head->GetLineNum(), "a rule with an empty head concludes nothing");
    std::set<std::string> bound;
    for (const Atom& a : r.body) {
      if (a.subject.variable) bound.insert(a.subject.iri);
      if (a.kind == AtomKind::kObjectProperty && a.object.variable) bound.insert(a.object.iri);
    }
    for (const Atom& a : r.head) {
      for (const Term* t : {&a.subject, &a.object}) {
        if (a.kind != AtomKind::kObjectProperty && t == &a.object) continue;
        if (t->variable && !bound.count(t->iri))
          fail(a.line, "head variable ?" + short_name(t->iri) + " is not bound by the rule body (the rule is not DL-safe)");
      }
    }
    if (r.label.empty()) r.label = "rule-" + std::to_string(out_.rules.size() + 1);
    out_.rules.push_back(std::move(r));
  }

  void rule_annotation(const XMLElement* c, Rule& r) const {
    const XMLElement* p = c->FirstChildElement();
    const XMLElement* v = p ? p->NextSiblingElement() : nullptr;
    if (!p || !v || local(p) != "AnnotationProperty") fail(c->GetLineNum(), "<Annotation> needs a property and a value");
    const std::string iri = iri_of(p);
    const char* t = v->GetText();
    const std::string text = t ? t : "";
    if (iri == std::string(kRdfsNs) + "label") r.label = text;
    else if (iri == std::string(kRdfsNs) + "comment") r.comment = text;
    else if (short_name(iri) == "surgautoPriority") {
      std::size_t used = 0;
      int value = 0;
      try {
        value = std::stoi(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size() || value < -30000 || value > 30000)
        fail(v->GetLineNum(), "surgautoPriority must be an integer in [-30000, 30000], found '" + text + "'");
      r.has_priority = true;
      r.priority = value;
    }
  }

  std::string name_;
  std::string prefix_;
  std::string base_;
  std::map<std::string, std::string> prefixes_;
  Ontology out_;
};

}  // namespace

Ontology read_ontology_text(const std::string& text, const std::string& name) { return Reader(name).run(text); }

Ontology read_ontology_file(const std::string& path) {
  return read_ontology_text(io::read_input_file(path, "cannot open the ontology file"), path);
}

}  // namespace surgauto::knowledge
