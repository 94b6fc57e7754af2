# The floating-point rules every surgauto target follows, carried by an interface target that
# core links PUBLIC so that consumers inherit them:
#   -ffp-contract=off  no fused multiply-add contraction: the same source gives the same bits
#                      whatever the optimisation level;
#   no -ffast-math / -Ofast (and -fno-fast-math to undo one a parent project set).
# The promise (as MuJoCo states it): bit-exact results for the same version, compiler, flags and
# architecture.
add_library(surgauto_fp_rules INTERFACE)
add_library(surgauto::fp_rules ALIAS surgauto_fp_rules)
set_target_properties(surgauto_fp_rules PROPERTIES EXPORT_NAME fp_rules)
target_compile_options(surgauto_fp_rules INTERFACE
  $<$<COMPILE_LANGUAGE:CXX,C>:-ffp-contract=off -fno-fast-math>)

# Warnings for surgauto's own code (not exported).
add_library(surgauto_warnings INTERFACE)
target_compile_options(surgauto_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
if(SURGAUTO_WERROR)
  target_compile_options(surgauto_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_fp_rules EXPORT surgautoTargets)
endif()
