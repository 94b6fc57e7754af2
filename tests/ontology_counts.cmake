# Expected sizes of a task's knowledge, counted at configure time from the files themselves, so the
# knowledge tests compare the compiler's figures with an independent count instead of a number
# written into the test (a changed ontology changes both; a changed compiler changes one).
#
# surgauto_ontology_counts(OWX PREFIX) sets in the caller's scope:
#   PREFIX_SWRL_RULES   the <DLSafeRule> elements of OWX
#   PREFIX_RINGS        the individuals asserted to be of class #Ring
#   PREFIX_RING_RULES   the SWRL rules that use the variable ?r (urn:swrl:var#r)
#   PREFIX_GROUND_RULES what grounding gives under the model the ontology is written to: a rule over
#                       ?r grounds once per ring, every other rule once
# surgauto_situation_count(JSON VAR) sets VAR to the number of situations (their "name" fields).
# Both files become configure dependencies: editing one re-runs the count.
function(surgauto_ontology_counts owx prefix)
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${owx})
  file(STRINGS ${owx} lines REGEX "<DLSafeRule>|</DLSafeRule>|urn:swrl:var#r\"|<ClassAssertion><Class IRI=\"#Ring\"/>")
  set(rules 0)
  set(ring_rules 0)
  set(rings 0)
  set(in_rule OFF)
  set(over_r OFF)
  foreach(line IN LISTS lines)
    if(line MATCHES "<DLSafeRule>")
      math(EXPR rules "${rules} + 1")
      set(in_rule ON)
      set(over_r OFF)
    endif()
    if(in_rule AND line MATCHES "urn:swrl:var#r\"")
      set(over_r ON)
    endif()
    if(line MATCHES "</DLSafeRule>")
      if(over_r)
        math(EXPR ring_rules "${ring_rules} + 1")
      endif()
      set(in_rule OFF)
    endif()
    if(line MATCHES "<ClassAssertion><Class IRI=\"#Ring\"/><NamedIndividual ")
      math(EXPR rings "${rings} + 1")
    endif()
  endforeach()
  if(rules EQUAL 0 OR rings EQUAL 0)
    message(FATAL_ERROR "surgauto_ontology_counts: ${owx}: found ${rules} SWRL rules and ${rings} rings")
  endif()
  math(EXPR ground "${rules} - ${ring_rules} + ${ring_rules} * ${rings}")
  set(${prefix}_SWRL_RULES ${rules} PARENT_SCOPE)
  set(${prefix}_RINGS ${rings} PARENT_SCOPE)
  set(${prefix}_RING_RULES ${ring_rules} PARENT_SCOPE)
  set(${prefix}_GROUND_RULES ${ground} PARENT_SCOPE)
endfunction()

function(surgauto_situation_count json var)
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${json})
  file(READ ${json} text)
  string(REGEX MATCHALL "\"name\"[ \t\r\n]*:" names "${text}")
  list(LENGTH names n)
  set(${var} ${n} PARENT_SCOPE)
endfunction()
