// Table-driven checks of which whole paths (debug notation) each light path expression matches.
#include "lpe/automaton.h"
#include "lpe/path_notation.h"
#include "lpe/presets.h"

#include <gtest/gtest.h>

#include <ostream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace {

constexpr bool kMatch = true;
constexpr bool kReject = false;

struct MatchRow {
    const char* name;        ///< the ctest name suffix: [A-Za-z0-9_], unique
    const char* expression;  ///< V-Ray syntax
    const char* path;        ///< debug notation
    bool matches;            ///< kMatch or kReject
};

// Printed by gtest when a row fails.
std::ostream& operator<<(std::ostream& os, const MatchRow& row) {
    return os << "'" << row.expression << "' on '" << row.path << "' expects "
              << (row.matches ? "a match" : "no match");
}

std::string join_errors(const std::vector<lpe::Diagnostic>& errors) {
    std::string out;
    for (const lpe::Diagnostic& d : errors) {
        out += (out.empty() ? "" : "; ") + d.message;
    }
    return out;
}

// Each row compiles its expression with CompiledExpression::compile, parses its path with
// parse_path and checks the match bit; each row is its own ctest entry, named by `name`.
// Expectations come from DESIGN.md ("The event alphabet", "The language") and lpe/parser.h, not
// from running the library.
//
// Suspected library bugs (rows kept with the documented expectation, failing until fixed):
//   none.
const std::vector<MatchRow> kRows = {
    // ---------------------------------------------------------------------------------------
    // Whole-path matching: an expression matches camera to emitter, never a prefix or suffix.
    {"whole_cl_on_cl", "CL", "C L", kMatch},
    {"whole_prefix_is_not_enough", "CR", "C R:D L", kReject},
    {"whole_suffix_is_not_enough", "RL", "C R:D L", kReject},
    {"whole_infix_is_not_enough", "R", "C R:D L", kReject},
    {"whole_cl_too_short_for_crl", "CL", "C R:D L", kReject},
    {"whole_crl_too_long_for_cl", "CRL", "C L", kReject},

    // ---------------------------------------------------------------------------------------
    // '.': any one vertex, the camera and the emitters included.
    {"dot_star_is_everything_cl", ".*", "C L", kMatch},
    {"dot_star_is_everything_long", ".*", "C R:D T:S R:G:m=car:lobe=coat B", kMatch},
    {"dot_dot_matches_camera_and_light", "..", "C L", kMatch},
    {"dot_dot_rejects_three_vertices", "..", "C R:D L", kReject},
    {"dot_alone_rejects_two_vertices", ".", "C L", kReject},
    {"dot_three_matches_crl", "...", "C R:D L", kMatch},
    {"dot_first_is_camera", ".RL", "C R:G L", kMatch},
    {"dot_last_is_emitter_o", "CR.", "C R:D O", kMatch},
    {"dot_last_is_emitter_b", "CR.", "C R:D B", kMatch},
    {"dot_middle_any_event", "C.L", "C T:s L", kMatch},
    {"dot_middle_volume", "C.L", "C V L", kMatch},
    {"dot_middle_needs_one", "C.L", "C L", kReject},
    {"dot_after_camera_emitter", "C.", "C B", kMatch},
    {"dot_star_l_ends_at_light", ".*L", "C R:D T:G L", kMatch},
    {"dot_star_l_rejects_object", ".*L", "C R:D O", kReject},

    // ---------------------------------------------------------------------------------------
    // Event letters C R T V L O B (bare R is <R.>, and so on).
    {"event_c_only_camera", "C.*", "C R:D L", kMatch},
    {"event_two_cameras_never", "CC.*", "C R:D L", kReject},
    {"event_r_reflection_d", "CRL", "C R:D L", kMatch},
    {"event_r_reflection_straight", "CRL", "C R:s L", kMatch},
    {"event_r_rejects_transmission", "CRL", "C T:D L", kReject},
    {"event_t_transmission_s", "CTL", "C T:S L", kMatch},
    {"event_t_transmission_g", "CTL", "C T:G L", kMatch},
    {"event_t_rejects_reflection", "CTL", "C R:S L", kReject},
    {"event_v_volume", "CVL", "C V L", kMatch},
    {"event_v_rejects_reflection", "CVL", "C R:D L", kReject},
    {"event_l_light", "CL", "C L:o=key", kMatch},
    {"event_l_rejects_object", "CL", "C O", kReject},
    {"event_o_emissive_object", "CO", "C O:o=lamp", kMatch},
    {"event_o_rejects_background", "CO", "C B", kReject},
    {"event_b_background", "CB", "C B", kMatch},
    {"event_b_rejects_light", "CB", "C L", kReject},
    {"event_c_in_set_first", "[CR]*L", "C R:D R:G L", kMatch},
    {"event_c_in_set_rejects_t", "[CR]*L", "C T:S L", kReject},

    // ---------------------------------------------------------------------------------------
    // Scattering letters D G S s: a bare D is <.D>, any R or T with that scattering.
    {"scatter_d_reflection", "CDL", "C R:D L", kMatch},
    {"scatter_d_transmission", "CDL", "C T:D L", kMatch},
    {"scatter_d_rejects_glossy", "CDL", "C R:G L", kReject},
    {"scatter_d_rejects_volume", "CDL", "C V L", kReject},
    {"scatter_g_glossy_plus", "CG+L", "C R:G T:G L", kMatch},
    {"scatter_g_plus_rejects_diffuse", "CG+L", "C R:G R:D L", kReject},
    {"scatter_singular_upper", "CSL", "C T:S L", kMatch},
    {"scatter_singular_rejects_straight", "CSL", "C T:s L", kReject},
    {"scatter_straight_lower", "CsL", "C T:s L", kMatch},
    {"scatter_straight_rejects_singular", "CsL", "C T:S L", kReject},
    {"scatter_rd_is_two_vertices", "CRDL", "C R:G T:D L", kMatch},
    {"scatter_rd_is_not_one_vertex", "CRDL", "C R:D L", kReject},
    {"scatter_d_never_on_light", "C.*D", "C R:D L", kReject},

    // ---------------------------------------------------------------------------------------
    // Tuples <event scatter labels...> with omitted slots ('.' by default).
    {"tuple_event_only", "C<R>L", "C R:S L", kMatch},
    {"tuple_event_only_rejects_t", "C<R>L", "C T:S L", kReject},
    {"tuple_dot_scatter_d", "C<.D>L", "C T:D L", kMatch},
    {"tuple_dot_scatter_rejects_g", "C<.D>L", "C T:G L", kReject},
    {"tuple_any", "C<.>L", "C V L", kMatch},
    {"tuple_any_any", "C<..>L", "C R:G L", kMatch},
    {"tuple_event_scatter", "C<TS>L", "C T:S L", kMatch},
    {"tuple_event_scatter_rejects_other", "C<TS>L", "C T:G L", kReject},
    {"tuple_straight_transmission", "C<Ts>L", "C T:s L", kMatch},
    {"tuple_straight_reflection", "C<Rs>L", "C R:s L", kMatch},
    {"tuple_straight_rejects_singular", "C<Ts>L", "C T:S L", kReject},
    {"tuple_label_only", "C<'1'>L", "C T:G:o=1 L", kMatch},
    {"tuple_label_only_rejects_unlabelled", "C<'1'>L", "C T:G L", kReject},
    {"tuple_dot_dot_label", "C<..'1'>L", "C R:D:o=1 L", kMatch},
    {"tuple_dot_label_slot", "C<RD.>L", "C R:D:o=anything L", kMatch},
    {"tuple_two_labels_both", "C<RD'1''m2'>L", "C R:D:o=1:m=2 L", kMatch},
    {"tuple_two_labels_one_missing", "C<RD'1''m2'>L", "C R:D:o=1 L", kReject},
    {"tuple_two_labels_order_free", "C<RD'm2''1'>L", "C R:D:m=2:o=1 L", kMatch},
    {"tuple_event_set", "C<[RT]D>L", "C T:D L", kMatch},
    {"tuple_event_set_rejects_scatter", "C<[RT]D>L", "C T:G L", kReject},
    {"tuple_scatter_set", "C<R[DS]>L", "C R:S L", kMatch},
    {"tuple_scatter_set_rejects", "C<R[DS]>L", "C R:G L", kReject},
    {"tuple_neg_scatter", "C<R[^D]>L", "C R:G L", kMatch},
    {"tuple_neg_scatter_rejects_d", "C<R[^D]>L", "C R:D L", kReject},
    {"tuple_neg_scatter_rejects_event", "C<R[^D]>L", "C T:G L", kReject},
    {"tuple_neg_event", "C<[^R]D>L", "C T:D L", kMatch},
    {"tuple_neg_event_rejects_r", "C<[^R]D>L", "C R:D L", kReject},
    {"tuple_volume_any", "C<V.>L", "C V L", kMatch},
    {"tuple_volume_diffuse_never", "C<VD>L", "C V L", kReject},
    {"tuple_light_any", "C<L.>", "C L", kMatch},
    {"tuple_light_rejects_object", "C<L.>", "C O", kReject},
    {"tuple_neg_label_slot", "C<R.[^'1']>L", "C R:G L", kMatch},
    {"tuple_neg_label_slot_rejects", "C<R.[^'1']>L", "C R:G:o=1 L", kReject},
    {"tuple_label_set_slot", "C<R.['1''2']>L", "C R:G:o=2 L", kMatch},
    {"tuple_label_set_slot_rejects", "C<R.['1''2']>L", "C R:G:o=3 L", kReject},

    // ---------------------------------------------------------------------------------------
    // Sets [..]: one vertex matching any member (events, scatterings, labels, tuples).
    {"set_events_o", "C[OB]", "C O", kMatch},
    {"set_events_b", "C[OB]", "C B", kMatch},
    {"set_events_rejects_l", "C[OB]", "C L", kReject},
    {"set_rt_reflection", "C[RT]L", "C R:G L", kMatch},
    {"set_rt_transmission", "C[RT]L", "C T:s L", kMatch},
    {"set_rt_rejects_volume", "C[RT]L", "C V L", kReject},
    {"set_scatters_g", "C<R[GS]>L", "C R:G L", kMatch},
    {"set_bare_scatters", "C[GS]L", "C T:S L", kMatch},
    {"set_bare_scatters_rejects_d", "C[GS]L", "C T:D L", kReject},
    {"set_mixed_event_or_scatter_r", "C[RD]L", "C R:G L", kMatch},
    {"set_mixed_event_or_scatter_d", "C[RD]L", "C T:D L", kMatch},
    {"set_mixed_event_or_scatter_rejects", "C[RD]L", "C T:G L", kReject},
    {"set_event_or_label_event", "C[T'1']L", "C T:G L", kMatch},
    {"set_event_or_label_label", "C[T'1']L", "C R:D:o=1 L", kMatch},
    {"set_event_or_label_rejects", "C[T'1']L", "C R:D L", kReject},
    {"set_tuples_light", "C[<L.>O]", "C L", kMatch},
    {"set_tuples_object", "C[<L.>O]", "C O", kMatch},
    {"set_tuples_rejects_background", "C[<L.>O]", "C B", kReject},
    {"set_two_tuples_rd", "C[<RD><TS>]L", "C R:D L", kMatch},
    {"set_two_tuples_ts", "C[<RD><TS>]L", "C T:S L", kMatch},
    {"set_two_tuples_rejects_rs", "C[<RD><TS>]L", "C R:S L", kReject},
    {"set_two_tuples_rejects_td", "C[<RD><TS>]L", "C T:D L", kReject},
    {"set_plus_repeats_any_member", "C[RT]+L", "C R:D T:S R:G L", kMatch},

    // ---------------------------------------------------------------------------------------
    // Negated sets [^..]: of events, of scatterings, of labels (one kind per set).
    {"negset_event_object", "C.*[^L]", "C R:D O", kMatch},
    {"negset_event_background", "C.*[^L]", "C B", kMatch},
    {"negset_event_rejects_light", "C.*[^L]", "C R:D L", kReject},
    {"negset_events_star", "C[^R]*L", "C T:S T:D L", kMatch},
    {"negset_events_star_empty", "C[^R]*L", "C L", kMatch},
    {"negset_events_star_rejects_r", "C[^R]*L", "C T:S R:D L", kReject},
    {"negset_two_events", "C[^RT]L", "C V L", kMatch},
    {"negset_two_events_rejects_t", "C[^RT]L", "C T:S L", kReject},
    {"negset_scatter_singular", "C[^DG]L", "C R:S L", kMatch},
    {"negset_scatter_straight", "C[^DG]L", "C T:s L", kMatch},
    {"negset_scatter_volume_has_none", "C[^DG]L", "C V L", kMatch},
    {"negset_scatter_rejects_d", "C[^DG]L", "C R:D L", kReject},
    {"negset_scatter_rejects_g", "C[^DG]L", "C T:G L", kReject},
    {"negset_labels_last_unlabelled", "C.*[^'1']", "C R:D L", kMatch},
    {"negset_labels_last_other_label", "C.*[^'1']", "C R:D L:o=2", kMatch},
    {"negset_labels_last_rejects", "C.*[^'1']", "C R:D L:o=1", kReject},
    {"negset_labels_qualify_dot_star", "C.[^'1''2']*L", "C R:D R:G L", kMatch},
    {"negset_labels_qualify_dot_star_empty", "C.[^'1''2']*L", "C L", kMatch},
    {"negset_labels_qualify_dot_star_rej1", "C.[^'1''2']*L", "C R:D R:G:o=1 L", kReject},
    {"negset_labels_qualify_dot_star_rej2", "C.[^'1''2']*L", "C R:D:o=2 L", kReject},

    // ---------------------------------------------------------------------------------------
    // Quantifiers ? * + {n} {n,} {n,m} {0}.
    {"quant_opt_zero", "CR?L", "C L", kMatch},
    {"quant_opt_one", "CR?L", "C R:G L", kMatch},
    {"quant_opt_rejects_two", "CR?L", "C R:D R:D L", kReject},
    {"quant_star_zero", "CR*L", "C L", kMatch},
    {"quant_star_three", "CR*L", "C R:D R:G R:S L", kMatch},
    {"quant_star_rejects_t", "CR*L", "C R:D T:S L", kReject},
    {"quant_plus_rejects_zero", "CR+L", "C L", kReject},
    {"quant_plus_one", "CR+L", "C R:D L", kMatch},
    {"quant_plus_two", "CR+L", "C R:D R:S L", kMatch},
    {"quant_exact_two", "CR{2}L", "C R:D R:G L", kMatch},
    {"quant_exact_two_rejects_one", "CR{2}L", "C R:D L", kReject},
    {"quant_exact_two_rejects_three", "CR{2}L", "C R:D R:D R:D L", kReject},
    {"quant_dot_exact_two", "C.{2}L", "C R:D T:S L", kMatch},
    {"quant_dot_exact_two_rejects_one", "C.{2}L", "C R:D L", kReject},
    {"quant_at_least_two_two", "CR{2,}L", "C R:D R:D L", kMatch},
    {"quant_at_least_two_four", "CR{2,}L", "C R:D R:D R:G R:S L", kMatch},
    {"quant_at_least_two_rejects_one", "CR{2,}L", "C R:D L", kReject},
    {"quant_at_least_zero", "CR{0,}L", "C L", kMatch},
    {"quant_range_one", "CR{1,3}L", "C R:D L", kMatch},
    {"quant_range_three", "CR{1,3}L", "C R:D R:D R:D L", kMatch},
    {"quant_range_rejects_zero", "CR{1,3}L", "C L", kReject},
    {"quant_range_rejects_four", "CR{1,3}L", "C R:D R:D R:D R:D L", kReject},
    {"quant_range_zero_one", "CR{0,1}L", "C L", kMatch},
    {"quant_range_exact", "CR{3,3}L", "C R:D R:D R:D L", kMatch},
    {"quant_range_exact_rejects_two", "CR{3,3}L", "C R:D R:D L", kReject},
    {"quant_zero_is_empty", "CR{0}L", "C L", kMatch},
    {"quant_zero_rejects_one", "CR{0}L", "C R:D L", kReject},
    {"quant_zero_zero_is_empty", "C.{0,0}L", "C L", kMatch},
    {"quant_zero_group", "C(RT){0}L", "C L", kMatch},
    {"quant_group_exact", "C(RT){2}L", "C R:D T:S R:G T:G L", kMatch},
    {"quant_group_exact_rejects_odd", "C(RT){2}L", "C R:D T:S R:G L", kReject},
    {"quant_rd_two_after", "C<RD>.{2}L", "C R:D R:G T:S L", kMatch},
    {"quant_rd_two_after_rejects_one", "C<RD>.{2}L", "C R:D R:G L", kReject},
    {"quant_tuple_plus", "C<RD>+L", "C R:D R:D L", kMatch},
    {"quant_tuple_plus_rejects_glossy", "C<RD>+L", "C R:D R:G L", kReject},

    // ---------------------------------------------------------------------------------------
    // Grouping and alternation ('|' has the lowest precedence).
    {"alt_lowest_right", "CRL|CO", "C O", kMatch},
    {"alt_lowest_left", "CRL|CO", "C R:D L", kMatch},
    {"alt_lowest_rejects_cro", "CRL|CO", "C R:D O", kReject},
    {"alt_three_ways", "CL|CO|CB", "C B", kMatch},
    {"alt_three_ways_rejects", "CL|CO|CB", "C R:D B", kReject},
    {"alt_in_group", "C(R|T)L", "C T:S L", kMatch},
    {"alt_in_group_rejects_v", "C(R|T)L", "C V L", kReject},
    {"alt_group_plus", "C(R|T)+L", "C R:D T:S R:G L", kMatch},
    {"alt_group_then_d", "C(R|T)DL", "C R:G T:D L", kMatch},
    {"alt_group_then_d_rejects", "C(R|T)DL", "C R:G T:G L", kReject},
    {"alt_sequences_in_group", "C(RT|TR)L", "C T:S R:D L", kMatch},
    {"alt_sequences_in_group_rejects", "C(RT|TR)L", "C T:S T:S L", kReject},
    {"group_sequence_plus", "C(RD)+L", "C R:G T:D L", kMatch},
    {"group_sequence_plus_two", "C(RD)+L", "C R:D R:D R:G R:D L", kMatch},
    {"group_sequence_plus_rejects_odd", "C(RD)+L", "C R:D R:D R:D L", kReject},
    {"group_sequence_plus_rejects_one", "C(RD)+L", "C R:D L", kReject},
    {"group_nested", "C((R|T)G)*L", "C R:S T:G T:D R:G L", kMatch},
    {"group_nested_rejects", "C((R|T)G)*L", "C R:S T:D L", kReject},
    {"group_whole_expression", "(C.*L)", "C R:D L", kMatch},
    {"group_with_empty_alternative_via_opt", "C(R|T)?L", "C L", kMatch},

    // ---------------------------------------------------------------------------------------
    // Complement '^': taken over vertex sequences, binds tighter than concatenation and looser
    // than a quantifier, so ^R* is ^(R*); at the top level it is "every path e does not match".
    {"not_top_level_cl", "^(CL)", "C R:D L", kMatch},
    {"not_top_level_cl_rejects_cl", "^(CL)", "C L", kReject},
    {"not_top_level_background", "^(C.*B)", "C R:D L", kMatch},
    {"not_top_level_background_rejects", "^(C.*B)", "C R:D B", kReject},
    {"not_r_star_top_level_cl", "^R*", "C L", kMatch},
    {"not_r_star_top_level_crl", "^R*", "C R:D L", kMatch},
    {"not_r_star_inner_t", "C^R*L", "C T:S L", kMatch},
    {"not_r_star_inner_rejects_empty", "C^R*L", "C L", kReject},
    {"not_r_star_inner_rejects_one_r", "C^R*L", "C R:D L", kReject},
    {"not_r_star_inner_rejects_two_r", "C^R*L", "C R:D R:G L", kReject},
    {"not_r_star_inner_mixed", "C^R*L", "C R:D T:S L", kMatch},
    {"not_r_plus_empty", "C^(R+)L", "C L", kMatch},
    {"not_r_plus_transmission", "C^(R+)L", "C T:S L", kMatch},
    {"not_r_plus_rt", "C^(R+)L", "C R:D T:D L", kMatch},
    {"not_r_plus_tr", "C^(R+)L", "C T:D R:D L", kMatch},
    {"not_r_plus_rejects_r", "C^(R+)L", "C R:D L", kReject},
    {"not_r_plus_rejects_rr", "C^(R+)L", "C R:D R:S L", kReject},
    {"not_binds_tighter_than_concat_o", "^CL", "C O", kReject},
    {"not_binds_tighter_than_concat_l", "^CL", "C R:D L", kMatch},
    {"not_binds_tighter_than_concat_cl", "^CL", "C L", kReject},
    {"not_c_then_rl_rejects_crl", "^CRL", "C R:D L", kReject},
    {"not_c_then_rl_longer", "^CRL", "C T:S R:D L", kMatch},
    {"not_c_then_rl_rejects_co", "^CRL", "C O", kReject},
    {"not_single_r_empty", "C^RL", "C L", kMatch},
    {"not_single_r_two", "C^RL", "C R:D R:D L", kMatch},
    {"not_single_r_rejects_one", "C^RL", "C R:G L", kReject},
    {"not_dot_plus_only_empty", "C^.+L", "C L", kMatch},
    {"not_dot_plus_rejects_one", "C^.+L", "C R:D L", kReject},
    {"not_dot_star_never", "C^.*L", "C L", kReject},
    {"not_double_complement", "C^^RL", "C R:D L", kMatch},
    {"not_double_complement_rejects", "C^^RL", "C T:D L", kReject},
    {"not_label_vertex_one", "C^'1'L", "C R:D L", kMatch},
    {"not_label_vertex_empty", "C^'1'L", "C L", kMatch},
    {"not_label_vertex_rejects", "C^'1'L", "C R:D:o=1 L", kReject},
    {"not_label_vertex_two", "C^'1'L", "C R:D:o=1 R:D L", kMatch},
    {"not_and_light_g", "^(C<RD>.*) & C.*L", "C R:G L", kMatch},
    {"not_and_light_direct", "^(C<RD>.*) & C.*L", "C L", kMatch},
    {"not_and_light_rejects_rd", "^(C<RD>.*) & C.*L", "C R:D T:S L", kReject},
    {"not_and_light_rejects_o", "^(C<RD>.*) & C.*L", "C R:G O", kReject},

    // ---------------------------------------------------------------------------------------
    // Intersection, union, difference: '&' binds tighter than '|' and '-'.
    {"and_starts_r_ends_l", "C.*L&CR.*", "C R:D T:S L", kMatch},
    {"and_starts_r_ends_l_rejects_t", "C.*L&CR.*", "C T:S L", kReject},
    {"and_starts_r_ends_l_rejects_o", "C.*L&CR.*", "C R:D O", kReject},
    {"and_three_way", "C.*L&CR.*&C.{2}", "C R:D L", kMatch},
    {"and_three_way_rejects", "C.*L&CR.*&C.{2}", "C R:D R:D L", kReject},
    {"and_tighter_than_or_left", "CL|CO&CB", "C L", kMatch},
    {"and_tighter_than_or_left_rejects", "CL|CO&CB", "C O", kReject},
    {"and_tighter_than_or_right", "CO|C.*&CL", "C O", kMatch},
    {"and_tighter_than_or_right_l", "CO|C.*&CL", "C L", kMatch},
    {"and_tighter_than_or_right_rejects", "CO|C.*&CL", "C B", kReject},
    {"and_tighter_than_minus", "C.*-CO&C.*O", "C L", kMatch},
    {"and_tighter_than_minus_rejects", "C.*-CO&C.*O", "C O", kReject},
    {"and_tighter_than_minus_ro", "C.*-CO&C.*O", "C R:D O", kMatch},
    {"and_in_group_vertex", "C(R&D)L", "C R:D L", kMatch},
    {"and_in_group_vertex_rejects_g", "C(R&D)L", "C R:G L", kReject},
    {"and_in_group_vertex_rejects_t", "C(R&D)L", "C T:D L", kReject},
    {"or_union", "CL|CO", "C O", kMatch},
    {"or_union_rejects", "CL|CO", "C B", kReject},
    {"minus_difference", "C.*L-CRL", "C R:D R:D L", kMatch},
    {"minus_difference_direct", "C.*L-CRL", "C L", kMatch},
    {"minus_difference_rejects", "C.*L-CRL", "C R:D L", kReject},
    {"minus_not_light", "C.*-C.*L", "C R:D B", kMatch},
    {"minus_not_light_rejects", "C.*-C.*L", "C R:D L", kReject},
    {"minus_left_assoc_b", "C.*-CL-CO", "C B", kMatch},
    {"minus_left_assoc_rejects_o", "C.*-CL-CO", "C O", kReject},
    {"minus_left_assoc_rejects_l", "C.*-CL-CO", "C L", kReject},
    {"minus_in_group_vertex", "C(.-R)L", "C T:S L", kMatch},
    {"minus_in_group_vertex_rejects", "C(.-R)L", "C R:S L", kReject},
    {"minus_parenthesised_union_l", "(CL|CO)-CO", "C L", kMatch},
    {"minus_parenthesised_union_rejects", "(CL|CO)-CO", "C O", kReject},
    {"or_parenthesised_minus_l", "CL|(CO-CO)", "C L", kMatch},
    {"or_parenthesised_minus_rejects", "CL|(CO-CO)", "C O", kReject},
    {"and_with_complement_no_label", "C.*L&^(C.*'1'.*)", "C R:D L", kMatch},
    {"and_with_complement_rejects_label", "C.*L&^(C.*'1'.*)", "C R:D:o=1 L", kReject},
    {"and_with_complement_rejects_light_label", "C.*L&^(C.*'1'.*)", "C R:D L:o=1", kReject},
    {"and_with_complement_rejects_object", "C.*L&^(C.*'1'.*)", "C R:D O", kReject},

    // ---------------------------------------------------------------------------------------
    // Postfix labels qualify the previous vertex: R'1' is <R.'1'>, <RD>'1' is <RD'1'>,
    // .'m1'+ is (<..'m1'>)+.
    {"qual_r_label", "CR'1'L", "C R:D:o=1 L", kMatch},
    {"qual_r_label_rejects_unlabelled", "CR'1'L", "C R:D L", kReject},
    {"qual_r_label_rejects_t", "CR'1'L", "C T:D:o=1 L", kReject},
    {"qual_tuple_label", "C<RD>'1'L", "C R:D:o=1 L", kMatch},
    {"qual_tuple_label_is_one_vertex", "C<RD>'1'L", "C R:D R:D:o=1 L", kReject},
    {"qual_tuple_label_rejects_glossy", "C<RD>'1'L", "C R:G:o=1 L", kReject},
    {"qual_dot_label_plus_all", "C.'m1'+L", "C R:D:m=1 R:G:m=1 L", kMatch},
    {"qual_dot_label_plus_one", "C.'m1'+L", "C T:S:o=m1 L", kMatch},
    {"qual_dot_label_plus_rejects_last", "C.'m1'+L", "C R:D:m=1 R:G L", kReject},
    {"qual_dot_label_plus_rejects_first", "C.'m1'+L", "C R:D R:G:m=1 L", kReject},
    {"qual_two_labels", "CR'1''m2'L", "C R:D:o=1:m=2 L", kMatch},
    {"qual_two_labels_rejects_one", "CR'1''m2'L", "C R:D:m=2 L", kReject},
    {"qual_label_set", "CR['1''2']L", "C R:D:o=2 L", kMatch},
    {"qual_label_set_rejects_other", "CR['1''2']L", "C R:D:o=3 L", kReject},
    {"qual_label_set_rejects_unlabelled", "CR['1''2']L", "C R:D L", kReject},
    {"qual_camera_label", "C'1'.*", "C:o=1 R:D L", kMatch},
    {"qual_camera_label_not_first_hit", "C'1'.*", "C R:D:o=1 L", kReject},
    {"qual_light_label", "C.*L'key'", "C R:D L:o=key", kMatch},
    {"qual_light_label_rejects_other", "C.*L'key'", "C R:D L:o=fill", kReject},
    {"qual_light_label_rejects_object", "C.*L'key'", "C R:D O:o=key", kReject},
    {"qual_neg_label_light", "C<RD>L[^'key']", "C R:D L:o=fill", kMatch},
    {"qual_neg_label_light_unlabelled", "C<RD>L[^'key']", "C R:D L", kMatch},
    {"qual_neg_label_light_rejects", "C<RD>L[^'key']", "C R:D L:o=key", kReject},
    {"qual_after_tuple_then_nothing", "C<RD>[^'key']", "C R:D L", kReject},

    // ---------------------------------------------------------------------------------------
    // Labels as vertices of their own: after a quantifier, at the start of a group or after '|'.
    {"own_label_after_star", "C.*'1'L", "C R:D R:G:o=1 L", kMatch},
    {"own_label_after_star_only", "C.*'1'L", "C R:D:o=1 L", kMatch},
    {"own_label_after_star_rejects", "C.*'1'L", "C R:D:o=1 R:G L", kReject},
    {"own_label_after_plus_osl", "C[GD]+'wall'L", "C R:D T:S:o=wall L", kMatch},
    {"own_label_after_plus_osl_rejects", "C[GD]+'wall'L", "C R:D:o=wall L", kReject},
    {"own_label_after_plus_osl_two", "C[GD]+'wall'L", "C R:D R:G R:D:o=wall L", kMatch},
    {"own_label_after_r_plus", "CR+'1'L", "C R:D T:S:o=1 L", kMatch},
    {"own_label_after_r_plus_rejects", "CR+'1'L", "C R:D:o=1 L", kReject},
    {"own_label_group_start", "C('1'R)L", "C T:S:o=1 R:D L", kMatch},
    {"own_label_group_start_rejects", "C('1'R)L", "C R:D:o=1 L", kReject},
    {"own_label_group_plus", "C('1')+L", "C R:D:o=1 T:S:o=1 L", kMatch},
    {"own_label_group_plus_rejects", "C('1')+L", "C R:D:o=1 T:S L", kReject},
    {"own_label_after_bar", "C(T|'1')L", "C R:D:o=1 L", kMatch},
    {"own_label_after_bar_t", "C(T|'1')L", "C T:S L", kMatch},
    {"own_label_after_bar_rejects", "C(T|'1')L", "C R:D L", kReject},
    {"own_label_last_vertex", "C.*'key'", "C R:D L:o=key", kMatch},
    {"own_label_last_vertex_object", "C.*'key'", "C R:D O:o=key", kMatch},
    {"own_label_last_vertex_rejects", "C.*'key'", "C R:D L:o=fill", kReject},

    // ---------------------------------------------------------------------------------------
    // Material labels ('m' prefix), reserved lobe labels, light labels.
    {"mat_m1_material", "C<RD'm1'>L", "C R:D:m=1 L", kMatch},
    {"mat_m1_object_named_m1", "C<RD'm1'>L", "C R:D:o=m1 L", kMatch},
    {"mat_m1_rejects_object_1", "C<RD'm1'>L", "C R:D:o=1 L", kReject},
    {"mat_m1_rejects_material_m1", "C<RD'm1'>L", "C R:D:m=m1 L", kReject},
    {"mat_m1_rejects_material_11", "C<RD'm1'>L", "C R:D:m=11 L", kReject},
    {"mat_object_label_rejects_material", "C<RD'1'>L", "C R:D:m=1 L", kReject},
    {"mat_mmirror_object", "C<R.'mirror'>L", "C R:S:o=mirror L", kMatch},
    {"mat_mmirror_material_irror", "C<R.'mirror'>L", "C R:S:m=irror L", kMatch},
    {"lobe_mcoat_matches_coat", "C<R.'mcoat'>L", "C R:G:lobe=coat L", kMatch},
    {"lobe_mcoat_rejects_sheen", "C<R.'mcoat'>L", "C R:G:lobe=sheen L", kReject},
    {"lobe_mcoat_rejects_no_lobe", "C<R.'mcoat'>L", "C R:G:m=car L", kReject},
    {"lobe_mcoat_object_named_mcoat", "C<R.'mcoat'>L", "C R:G:o=mcoat L", kMatch},
    {"lobe_coat_without_m_rejects", "C<R.'coat'>L", "C R:G:lobe=coat L", kReject},
    {"lobe_msheen_matches_sheen", "C<R.'msheen'>L", "C R:G:lobe=sheen L", kMatch},
    {"lobe_msheen_rejects_coat", "C<R.'msheen'>L", "C R:G:lobe=coat L", kReject},
    {"lobe_and_material_both", "C<R.'mcoat''mcar'>L", "C R:G:m=car:lobe=coat L", kMatch},
    {"lobe_and_material_rejects", "C<R.'mcoat''mcar'>L", "C R:G:m=bus:lobe=coat L", kReject},
    {"light_label_tuple", "C<L'key'>", "C L:o=key", kMatch},
    {"light_label_tuple_rejects_object", "C<L'key'>", "C O:o=key", kReject},
    {"light_label_tuple_rejects_other", "C<L'key'>", "C L:o=fill", kReject},
    {"light_label_after_bounce", "C<RD>L'key'", "C R:D L:o=key", kMatch},
    {"light_label_delta_invisible", "C<RD>L'key'", "C R:D L:o=key:delta", kMatch},
    {"light_delta_invisible_unlabelled", "C<RD>L", "C R:D L:delta", kMatch},
    {"light_label_in_set", "C<RD>[<L'key'>O]", "C R:D L:o=key", kMatch},
    {"light_label_in_set_object", "C<RD>[<L'key'>O]", "C R:D O", kMatch},
    {"light_label_in_set_rejects", "C<RD>[<L'key'>O]", "C R:D L:o=fill", kReject},

    // ---------------------------------------------------------------------------------------
    // Whitespace outside labels is ignored.
    {"space_around_atoms", "C <RD> L", "C R:D L", kMatch},
    {"space_around_quantifier", "C . * L", "C R:D R:G L", kMatch},
    {"space_around_booleans", "( C.* ) - ( C.'mcoat'.* )", "C R:G:lobe=coat L", kReject},
    {"space_in_tuple", "C< R [GS] 'm1' >L", "C R:S:m=1 L", kMatch},

    // ---------------------------------------------------------------------------------------
    // V-Ray "Advanced light path expressions": C.*L
    {"vray_full_direct", "C.*L", "C L", kMatch},
    {"vray_full_long", "C.*L", "C R:D R:G T:S L:o=key", kMatch},
    {"vray_full_rejects_object", "C.*L", "C R:D O", kReject},
    {"vray_full_rejects_background", "C.*L", "C B", kReject},

    // CRL and C<R.>L
    {"vray_crl_diffuse", "CRL", "C R:D L", kMatch},
    {"vray_crl_singular", "CRL", "C R:S L", kMatch},
    {"vray_crl_rejects_t", "CRL", "C T:S L", kReject},
    {"vray_crl_rejects_two", "CRL", "C R:D R:D L", kReject},
    {"vray_crl_rejects_object", "CRL", "C R:D O", kReject},
    {"vray_crdotl_glossy", "C<R.>L", "C R:G L", kMatch},
    {"vray_crdotl_labelled", "C<R.>L", "C R:D:o=floor:m=wood L", kMatch},
    {"vray_crdotl_rejects_direct", "C<R.>L", "C L", kReject},
    {"vray_crdotl_rejects_t", "C<R.>L", "C T:G L", kReject},

    // CR.+L
    {"vray_indirect_two", "CR.+L", "C R:D R:G L", kMatch},
    {"vray_indirect_mixed", "CR.+L", "C R:D T:S V L", kMatch},
    {"vray_indirect_rejects_direct", "CR.+L", "C R:D L", kReject},
    {"vray_indirect_rejects_t_first", "CR.+L", "C T:S R:D L", kReject},
    {"vray_indirect_rejects_object", "CR.+L", "C R:D R:D O", kReject},

    // CR?L
    {"vray_opt_direct", "CR?L", "C L", kMatch},
    {"vray_opt_one", "CR?L", "C R:S L", kMatch},
    {"vray_opt_rejects_two", "CR?L", "C R:D R:G L", kReject},
    {"vray_opt_rejects_t", "CR?L", "C T:D L", kReject},

    // C<RD>L
    {"vray_lighting_match", "C<RD>L", "C R:D L", kMatch},
    {"vray_lighting_labelled", "C<RD>L", "C R:D:o=floor:m=wood L:o=key", kMatch},
    {"vray_lighting_rejects_glossy", "C<RD>L", "C R:G L", kReject},
    {"vray_lighting_rejects_td", "C<RD>L", "C T:D L", kReject},
    {"vray_lighting_rejects_object", "C<RD>L", "C R:D O", kReject},

    // C<R[GS]>L
    {"vray_specular_glossy", "C<R[GS]>L", "C R:G L", kMatch},
    {"vray_specular_singular", "C<R[GS]>L", "C R:S L", kMatch},
    {"vray_specular_rejects_diffuse", "C<R[GS]>L", "C R:D L", kReject},
    {"vray_specular_rejects_straight", "C<R[GS]>L", "C R:s L", kReject},
    {"vray_specular_rejects_t", "C<R[GS]>L", "C T:G L", kReject},

    // C<RD'1'>L
    {"vray_rd1_match", "C<RD'1'>L", "C R:D:o=1 L", kMatch},
    {"vray_rd1_with_material", "C<RD'1'>L", "C R:D:o=1:m=x L", kMatch},
    {"vray_rd1_rejects_unlabelled", "C<RD'1'>L", "C R:D L", kReject},
    {"vray_rd1_rejects_other", "C<RD'1'>L", "C R:D:o=2 L", kReject},
    {"vray_rd1_rejects_glossy", "C<RD'1'>L", "C R:G:o=1 L", kReject},

    // C<RD[^'1']>L
    {"vray_rd_not1_unlabelled", "C<RD[^'1']>L", "C R:D L", kMatch},
    {"vray_rd_not1_other", "C<RD[^'1']>L", "C R:D:o=2 L", kMatch},
    {"vray_rd_not1_material_1", "C<RD[^'1']>L", "C R:D:m=1 L", kMatch},
    {"vray_rd_not1_rejects_1", "C<RD[^'1']>L", "C R:D:o=1 L", kReject},
    {"vray_rd_not1_rejects_glossy", "C<RD[^'1']>L", "C R:G L", kReject},

    // C<RD>(.+L|.*[OB])
    {"vray_gi_indirect_light", "C<RD>(.+L|.*[OB])", "C R:D R:G L", kMatch},
    {"vray_gi_object", "C<RD>(.+L|.*[OB])", "C R:D O", kMatch},
    {"vray_gi_background", "C<RD>(.+L|.*[OB])", "C R:D B", kMatch},
    {"vray_gi_background_later", "C<RD>(.+L|.*[OB])", "C R:D T:S B", kMatch},
    {"vray_gi_rejects_direct", "C<RD>(.+L|.*[OB])", "C R:D L", kReject},
    {"vray_gi_rejects_glossy_first", "C<RD>(.+L|.*[OB])", "C R:G R:D L", kReject},
    {"vray_gi_rejects_camera_object", "C<RD>(.+L|.*[OB])", "C O", kReject},

    // C<T[GS]><RD>L
    {"vray_t1rd_glossy", "C<T[GS]><RD>L", "C T:G R:D L", kMatch},
    {"vray_t1rd_singular", "C<T[GS]><RD>L", "C T:S R:D L", kMatch},
    {"vray_t1rd_rejects_td", "C<T[GS]><RD>L", "C T:D R:D L", kReject},
    {"vray_t1rd_rejects_no_t", "C<T[GS]><RD>L", "C R:D L", kReject},
    {"vray_t1rd_rejects_two_t", "C<T[GS]><RD>L", "C T:S T:S R:D L", kReject},

    // C<T[GS]><T[GS]><RD>L
    {"vray_t2rd_match", "C<T[GS]><T[GS]><RD>L", "C T:S T:G R:D L", kMatch},
    {"vray_t2rd_rejects_one_t", "C<T[GS]><T[GS]><RD>L", "C T:S R:D L", kReject},
    {"vray_t2rd_rejects_reflection", "C<T[GS]><T[GS]><RD>L", "C T:S R:S R:D L", kReject},
    {"vray_t2rd_rejects_three_t", "C<T[GS]><T[GS]><RD>L", "C T:S T:S T:S R:D L", kReject},

    // C<T[GS]>+<RD>L
    {"vray_tplusrd_one", "C<T[GS]>+<RD>L", "C T:S R:D L", kMatch},
    {"vray_tplusrd_three", "C<T[GS]>+<RD>L", "C T:S T:G T:S R:D L", kMatch},
    {"vray_tplusrd_rejects_zero", "C<T[GS]>+<RD>L", "C R:D L", kReject},
    {"vray_tplusrd_rejects_extra_bounce", "C<T[GS]>+<RD>L", "C T:S R:D R:D L", kReject},
    {"vray_tplusrd_rejects_td", "C<T[GS]>+<RD>L", "C T:D R:D L", kReject},

    // C.'1'.*
    {"vray_obj1_first_hit", "C.'1'.*", "C R:D:o=1 L", kMatch},
    {"vray_obj1_first_hit_long", "C.'1'.*", "C R:D:o=1 R:D:o=2 B", kMatch},
    {"vray_obj1_first_hit_may_be_light", "C.'1'.*", "C L:o=1", kMatch},
    {"vray_obj1_rejects_unlabelled", "C.'1'.*", "C R:D L", kReject},
    {"vray_obj1_rejects_second_hit", "C.'1'.*", "C R:D R:D:o=1 L", kReject},
    {"vray_obj1_rejects_material_1", "C.'1'.*", "C R:D:m=1 L", kReject},

    // C.'cube'.*
    {"vray_cube_first_hit", "C.'cube'.*", "C R:D:o=cube L", kMatch},
    {"vray_cube_through_glass", "C.'cube'.*", "C T:S:o=cube R:D B", kMatch},
    {"vray_cube_rejects_second_hit", "C.'cube'.*", "C R:D R:D:o=cube L", kReject},
    {"vray_cube_rejects_material_cube", "C.'cube'.*", "C R:D:m=cube L", kReject},
    {"vray_cube_rejects_prefix_match", "C.'cube'.*", "C R:D:o=cubes L", kReject},

    // C.'m1'.*
    {"vray_m1_material", "C.'m1'.*", "C R:D:m=1 L", kMatch},
    {"vray_m1_object_named_m1", "C.'m1'.*", "C R:G:o=m1 O", kMatch},
    {"vray_m1_rejects_object_1", "C.'m1'.*", "C R:D:o=1 L", kReject},
    {"vray_m1_rejects_material_11", "C.'m1'.*", "C R:D:m=11 L", kReject},
    {"vray_m1_rejects_second_hit", "C.'m1'.*", "C R:D R:D:m=1 L", kReject},

    // C.'mmyMaterial'.*
    {"vray_mymat_material", "C.'mmyMaterial'.*", "C R:D:m=myMaterial L", kMatch},
    {"vray_mymat_object_label", "C.'mmyMaterial'.*", "C R:D:o=mmyMaterial L", kMatch},
    {"vray_mymat_rejects_case", "C.'mmyMaterial'.*", "C R:D:m=mymaterial L", kReject},
    {"vray_mymat_rejects_object_without_m", "C.'mmyMaterial'.*", "C R:D:o=myMaterial L", kReject},
    {"vray_mymat_rejects_second_hit", "C.'mmyMaterial'.*", "C R:D R:D:m=myMaterial L", kReject},

    // C.[^'m1'].*
    {"vray_not_m1_unlabelled", "C.[^'m1'].*", "C R:D L", kMatch},
    {"vray_not_m1_other_material", "C.[^'m1'].*", "C R:D:m=2 L", kMatch},
    {"vray_not_m1_object_1", "C.[^'m1'].*", "C R:D:o=1 L", kMatch},
    {"vray_not_m1_direct_light", "C.[^'m1'].*", "C L", kMatch},
    {"vray_not_m1_second_hit_free", "C.[^'m1'].*", "C R:D R:D:m=1 L", kMatch},
    {"vray_not_m1_rejects_material", "C.[^'m1'].*", "C R:D:m=1 L", kReject},
    {"vray_not_m1_rejects_object_m1", "C.[^'m1'].*", "C R:D:o=m1 L", kReject},

    // CR[^'1''2'].+L
    {"vray_r_not12_unlabelled", "CR[^'1''2'].+L", "C R:D R:D L", kMatch},
    {"vray_r_not12_other", "CR[^'1''2'].+L", "C R:D:o=3 R:D L", kMatch},
    {"vray_r_not12_material_1", "CR[^'1''2'].+L", "C R:D:m=1 R:D L", kMatch},
    {"vray_r_not12_later_label_free", "CR[^'1''2'].+L", "C R:D R:D:o=1 L", kMatch},
    {"vray_r_not12_rejects_1", "CR[^'1''2'].+L", "C R:D:o=1 R:D L", kReject},
    {"vray_r_not12_rejects_2", "CR[^'1''2'].+L", "C R:G:o=2 R:D L", kReject},
    {"vray_r_not12_rejects_direct", "CR[^'1''2'].+L", "C R:D L", kReject},
    {"vray_r_not12_rejects_t_first", "CR[^'1''2'].+L", "C T:D R:D L", kReject},

    // (C.*)-(C.'mcoat'.*)
    {"vray_no_coat_plain", "(C.*)-(C.'mcoat'.*)", "C R:D L", kMatch},
    {"vray_no_coat_sheen", "(C.*)-(C.'mcoat'.*)", "C R:G:lobe=sheen L", kMatch},
    {"vray_no_coat_second_hit_coat", "(C.*)-(C.'mcoat'.*)", "C R:D R:G:lobe=coat L", kMatch},
    {"vray_no_coat_background", "(C.*)-(C.'mcoat'.*)", "C B", kMatch},
    {"vray_no_coat_rejects_coat", "(C.*)-(C.'mcoat'.*)", "C R:G:lobe=coat L", kReject},
    {"vray_no_coat_rejects_car_coat", "(C.*)-(C.'mcoat'.*)", "C R:G:m=car:lobe=coat L", kReject},

    // C<RD>.+L, C<RD>.*O, C<RD>.*B
    {"vray_gi_lights_match", "C<RD>.+L", "C R:D R:D L", kMatch},
    {"vray_gi_lights_long", "C<RD>.+L", "C R:D T:S R:G L", kMatch},
    {"vray_gi_lights_rejects_direct", "C<RD>.+L", "C R:D L", kReject},
    {"vray_gi_lights_rejects_object", "C<RD>.+L", "C R:D R:D O", kReject},
    {"vray_gi_emissive_direct", "C<RD>.*O", "C R:D O", kMatch},
    {"vray_gi_emissive_indirect", "C<RD>.*O", "C R:D R:G O", kMatch},
    {"vray_gi_emissive_rejects_camera", "C<RD>.*O", "C O", kReject},
    {"vray_gi_emissive_rejects_light", "C<RD>.*O", "C R:D L", kReject},
    {"vray_gi_env_direct", "C<RD>.*B", "C R:D B", kMatch},
    {"vray_gi_env_indirect", "C<RD>.*B", "C R:D T:S B", kMatch},
    {"vray_gi_env_rejects_glossy", "C<RD>.*B", "C R:G B", kReject},
    {"vray_gi_env_rejects_object", "C<RD>.*B", "C R:D O", kReject},

    // (C<RD>.+L)|(C<RD>.*O)|(C<RD>.*B)
    {"vray_gi_union_light", "(C<RD>.+L)|(C<RD>.*O)|(C<RD>.*B)", "C R:D R:D L", kMatch},
    {"vray_gi_union_object", "(C<RD>.+L)|(C<RD>.*O)|(C<RD>.*B)", "C R:D O", kMatch},
    {"vray_gi_union_background", "(C<RD>.+L)|(C<RD>.*O)|(C<RD>.*B)", "C R:D R:G B", kMatch},
    {"vray_gi_union_rejects_direct", "(C<RD>.+L)|(C<RD>.*O)|(C<RD>.*B)", "C R:D L", kReject},
    {"vray_gi_union_rejects_glossy", "(C<RD>.+L)|(C<RD>.*O)|(C<RD>.*B)", "C R:G R:D L", kReject},

    // C<RD'cube'>L and (C<RD>L)-(C<RD'cube'>L)
    {"vray_rd_cube_match", "C<RD'cube'>L", "C R:D:o=cube L", kMatch},
    {"vray_rd_cube_with_material", "C<RD'cube'>L", "C R:D:o=cube:m=paint L", kMatch},
    {"vray_rd_cube_rejects_material", "C<RD'cube'>L", "C R:D:m=cube L", kReject},
    {"vray_rd_cube_rejects_glossy", "C<RD'cube'>L", "C R:G:o=cube L", kReject},
    {"vray_rd_cube_rejects_indirect", "C<RD'cube'>L", "C R:D:o=cube R:D L", kReject},
    {"vray_rd_minus_cube_plain", "(C<RD>L)-(C<RD'cube'>L)", "C R:D L", kMatch},
    {"vray_rd_minus_cube_other", "(C<RD>L)-(C<RD'cube'>L)", "C R:D:o=sphere L", kMatch},
    {"vray_rd_minus_cube_material", "(C<RD>L)-(C<RD'cube'>L)", "C R:D:m=cube L", kMatch},
    {"vray_rd_minus_cube_rejects_cube", "(C<RD>L)-(C<RD'cube'>L)", "C R:D:o=cube L", kReject},
    {"vray_rd_minus_cube_rejects_glossy", "(C<RD>L)-(C<RD'cube'>L)", "C R:G L", kReject},

    // C<TD>+L
    {"vray_sss_direct_one", "C<TD>+L", "C T:D L", kMatch},
    {"vray_sss_direct_two", "C<TD>+L", "C T:D T:D L", kMatch},
    {"vray_sss_direct_rejects_zero", "C<TD>+L", "C L", kReject},
    {"vray_sss_direct_rejects_rd", "C<TD>+L", "C R:D L", kReject},
    {"vray_sss_direct_rejects_then_rd", "C<TD>+L", "C T:D R:D L", kReject},

    // C<[RT][SG]>*<TD>.+L and C<[RT][SG]>+<TD>.+L
    {"vray_sss_any_no_spec", "C<[RT][SG]>*<TD>.+L", "C T:D R:D L", kMatch},
    {"vray_sss_any_behind_mirror", "C<[RT][SG]>*<TD>.+L", "C R:S T:D R:D L", kMatch},
    {"vray_sss_any_behind_two", "C<[RT][SG]>*<TD>.+L", "C R:G T:S T:D T:D L", kMatch},
    {"vray_sss_any_rejects_direct", "C<[RT][SG]>*<TD>.+L", "C T:D L", kReject},
    {"vray_sss_any_rejects_diffuse_first", "C<[RT][SG]>*<TD>.+L", "C R:D T:D R:D L", kReject},
    {"vray_sss_any_rejects_object", "C<[RT][SG]>*<TD>.+L", "C T:D R:D O", kReject},
    {"vray_sss_behind_match", "C<[RT][SG]>+<TD>.+L", "C R:S T:D R:D L", kMatch},
    {"vray_sss_behind_refraction", "C<[RT][SG]>+<TD>.+L", "C T:G T:D V L", kMatch},
    {"vray_sss_behind_rejects_none", "C<[RT][SG]>+<TD>.+L", "C T:D R:D L", kReject},
    {"vray_sss_behind_rejects_straight", "C<[RT][SG]>+<TD>.+L", "C T:s T:D R:D L", kReject},

    // C<R[GS]'m1'>.'m1'+L
    {"vray_m1_chain_two", "C<R[GS]'m1'>.'m1'+L", "C R:G:m=1 R:D:m=1 L", kMatch},
    {"vray_m1_chain_mixed", "C<R[GS]'m1'>.'m1'+L", "C R:S:m=1 T:S:m=1 R:D:o=m1 L", kMatch},
    {"vray_m1_chain_rejects_direct", "C<R[GS]'m1'>.'m1'+L", "C R:G:m=1 L", kReject},
    {"vray_m1_chain_rejects_break", "C<R[GS]'m1'>.'m1'+L", "C R:G:m=1 R:D L", kReject},
    {"vray_m1_chain_rejects_diffuse_first", "C<R[GS]'m1'>.'m1'+L", "C R:D:m=1 R:D:m=1 L", kReject},
    {"vray_m1_chain_rejects_tail", "C<R[GS]'m1'>.'m1'+L", "C R:G:m=1 R:D:m=1 R:D L", kReject},

    // CO and (C<RD>.*O)|(CO)
    {"vray_co_match", "CO", "C O", kMatch},
    {"vray_co_rejects_light", "CO", "C L", kReject},
    {"vray_co_rejects_bounce", "CO", "C R:D O", kReject},
    {"vray_emissive_gi_direct", "(C<RD>.*O)|(CO)", "C O", kMatch},
    {"vray_emissive_gi_bounce", "(C<RD>.*O)|(CO)", "C R:D O", kMatch},
    {"vray_emissive_gi_two", "(C<RD>.*O)|(CO)", "C R:D R:G O", kMatch},
    {"vray_emissive_gi_rejects_glossy", "(C<RD>.*O)|(CO)", "C R:G O", kReject},
    {"vray_emissive_gi_rejects_background", "(C<RD>.*O)|(CO)", "C B", kReject},
    {"vray_emissive_gi_rejects_light", "(C<RD>.*O)|(CO)", "C R:D L", kReject},

    // C<RD>(.+L|.*[OB])-(C<RD>.*B)
    {"vray_gi_minus_env_light", "C<RD>(.+L|.*[OB])-(C<RD>.*B)", "C R:D R:D L", kMatch},
    {"vray_gi_minus_env_object", "C<RD>(.+L|.*[OB])-(C<RD>.*B)", "C R:D O", kMatch},
    {"vray_gi_minus_env_rejects_env", "C<RD>(.+L|.*[OB])-(C<RD>.*B)", "C R:D B", kReject},
    {"vray_gi_minus_env_rejects_env_late", "C<RD>(.+L|.*[OB])-(C<RD>.*B)", "C R:D R:G B", kReject},
    {"vray_gi_minus_env_rejects_direct", "C<RD>(.+L|.*[OB])-(C<RD>.*B)", "C R:D L", kReject},

    // C<R[GS]'mcoat'>L and C<R[GS]'mcoat'>.+L
    {"vray_coat_glossy", "C<R[GS]'mcoat'>L", "C R:G:lobe=coat L", kMatch},
    {"vray_coat_with_material", "C<R[GS]'mcoat'>L", "C R:S:m=car:lobe=coat L", kMatch},
    {"vray_coat_rejects_base", "C<R[GS]'mcoat'>L", "C R:G:m=car L", kReject},
    {"vray_coat_rejects_diffuse", "C<R[GS]'mcoat'>L", "C R:D:lobe=coat L", kReject},
    {"vray_coat_rejects_indirect", "C<R[GS]'mcoat'>L", "C R:G:lobe=coat R:D L", kReject},
    {"vray_coat_indirect_match", "C<R[GS]'mcoat'>.+L", "C R:G:lobe=coat R:D L", kMatch},
    {"vray_coat_indirect_rejects_direct", "C<R[GS]'mcoat'>.+L", "C R:G:lobe=coat L", kReject},
    {"vray_coat_indirect_rejects_sheen", "C<R[GS]'mcoat'>.+L", "C R:G:lobe=sheen R:D L", kReject},

    // C<R[GS]'msheen'>L and C<R[GS]'msheen'>.+L
    {"vray_sheen_glossy", "C<R[GS]'msheen'>L", "C R:G:lobe=sheen L", kMatch},
    {"vray_sheen_singular", "C<R[GS]'msheen'>L", "C R:S:lobe=sheen L", kMatch},
    {"vray_sheen_rejects_coat", "C<R[GS]'msheen'>L", "C R:G:lobe=coat L", kReject},
    {"vray_sheen_rejects_diffuse", "C<R[GS]'msheen'>L", "C R:D:lobe=sheen L", kReject},
    {"vray_sheen_rejects_indirect", "C<R[GS]'msheen'>L", "C R:G:lobe=sheen R:D L", kReject},
    {"vray_sheen_indirect_match", "C<R[GS]'msheen'>.+L", "C R:G:lobe=sheen T:S R:D L", kMatch},
    {"vray_sheen_indirect_rejects_direct", "C<R[GS]'msheen'>.+L", "C R:G:lobe=sheen L", kReject},
    {"vray_sheen_indirect_rejects_object", "C<R[GS]'msheen'>.+L", "C R:G:lobe=sheen R:D O",
     kReject},

    // ---------------------------------------------------------------------------------------
    // Preset expressions not already on V-Ray's advanced page.
    {"preset_beauty_light", "C.*", "C R:D L", kMatch},
    {"preset_beauty_background", "C.*", "C B", kMatch},
    {"preset_self_illum_light", "C[OL]", "C L", kMatch},
    {"preset_self_illum_object", "C[OL]", "C O", kMatch},
    {"preset_self_illum_rejects_bg", "C[OL]", "C B", kReject},
    {"preset_self_illum_rejects_bounce", "C[OL]", "C R:D O", kReject},
    {"preset_background_match", "CB", "C B", kMatch},
    {"preset_background_rejects_bounce", "CB", "C R:S B", kReject},
    {"preset_sss_match", "C<TD>.+L", "C T:D T:D L", kMatch},
    {"preset_sss_rejects_direct", "C<TD>.+L", "C T:D L", kReject},
    {"preset_sss_rejects_rd", "C<TD>.+L", "C R:D T:D L", kReject},
    {"preset_reflection_match", "C<R[GS]>.+L", "C R:S R:D L", kMatch},
    {"preset_reflection_rejects_direct", "C<R[GS]>.+L", "C R:S L", kReject},
    {"preset_reflection_rejects_diffuse", "C<R[GS]>.+L", "C R:D R:D L", kReject},
    {"preset_refraction_match", "C<T[GS]>.+L", "C T:S T:S L", kMatch},
    {"preset_refraction_rejects_direct", "C<T[GS]>.+L", "C T:G L", kReject},
    {"preset_refraction_rejects_reflection", "C<T[GS]>.+L", "C R:S T:S L", kReject},
    {"preset_atmosphere_match", "CV.*", "C V R:D L", kMatch},
    {"preset_atmosphere_direct", "CV.*", "C V B", kMatch},
    {"preset_atmosphere_rejects_late_volume", "CV.*", "C R:D V L", kReject},
};

std::string row_name(const ::testing::TestParamInfo<MatchRow>& row_info) {
    return row_info.param.name;
}

class MatchTable : public ::testing::TestWithParam<MatchRow> {};

TEST_P(MatchTable, Matches) {
    const MatchRow& row = GetParam();
    const lpe::Expected<lpe::CompiledExpression> compiled =
        lpe::CompiledExpression::compile(row.expression);
    ASSERT_TRUE(compiled.has_value())
        << "'" << row.expression << "' does not compile: " << join_errors(compiled.errors());
    const lpe::Expected<lpe::Path> path = lpe::parse_path(row.path);
    ASSERT_TRUE(path.has_value()) << "'" << row.path
                                  << "' does not parse: " << join_errors(path.errors());
    EXPECT_EQ(compiled->matches(*path), row.matches) << row;
}

INSTANTIATE_TEST_SUITE_P(Rows, MatchTable, ::testing::ValuesIn(kRows), row_name);

// The table itself: enough rows, names unique and legal (gtest would reject them otherwise, but
// this says which one).
TEST(MatchTableRows, NamesAreUniqueAndLegal) {
    EXPECT_GE(kRows.size(), 320u);
    std::set<std::string_view> seen;
    for (const MatchRow& row : kRows) {
        const std::string_view name = row.name;
        EXPECT_TRUE(seen.insert(name).second) << "duplicate row name " << name;
        for (char c : name) {
            const bool legal = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')
                               || (c >= '0' && c <= '9') || c == '_';
            EXPECT_TRUE(legal) << "row name " << name << " has '" << c << "'";
        }
    }
}

// Paths each preset must accept and reject, by preset name.
struct PresetExpectation {
    std::string_view name;
    std::vector<const char*> accepted;
    std::vector<const char*> rejected;
};

const std::vector<PresetExpectation>& preset_expectations() {
    static const std::vector<PresetExpectation> kExpectations = {
        {"beauty", {"C L", "C R:D T:S B", "C O"}, {}},
        {"self_illumination", {"C L", "C O"}, {"C B", "C R:D L"}},
        {"background", {"C B"}, {"C R:D B", "C L"}},
        {"lighting", {"C R:D L"}, {"C R:G L", "C R:D R:D L"}},
        {"specular", {"C R:G L", "C R:S L"}, {"C R:D L", "C T:S L"}},
        {"gi", {"C R:D R:D L", "C R:D O", "C R:D B"}, {"C R:D L", "C R:G R:D L"}},
        {"sss", {"C T:D R:D L"}, {"C T:D L", "C R:D R:D L"}},
        {"reflection", {"C R:G R:D L", "C R:S T:S L"}, {"C R:G L", "C R:D R:D L"}},
        {"refraction", {"C T:S R:D L"}, {"C T:S L", "C R:S R:D L"}},
        {"atmosphere", {"C V L", "C V R:D B"}, {"C R:D L", "C R:D V L"}},
        {"direct_illumination", {"C R:D L", "C R:S L"}, {"C L", "C R:D R:D L", "C T:S L"}},
        {"direct_diffuse", {"C R:D L"}, {"C R:G L"}},
        {"direct_specular", {"C R:G L"}, {"C R:D L"}},
        {"full", {"C L", "C R:D T:S L"}, {"C R:D O", "C B"}},
        {"indirect", {"C R:D R:D L"}, {"C R:D L", "C T:S R:D L"}},
        {"indirect_diffuse", {"C R:D T:S L"}, {"C R:D L", "C R:G R:D L"}},
        {"indirect_specular", {"C R:G R:D L"}, {"C R:G L", "C R:D R:D L"}},
        {"self_illumination_no_lights", {"C O"}, {"C L", "C R:D O"}},
        {"gi_lights", {"C R:D R:G L"}, {"C R:D L", "C R:D O"}},
        {"gi_emissive", {"C R:D O", "C R:D T:S O"}, {"C O", "C R:D L"}},
        {"gi_environment", {"C R:D B", "C R:D R:D B"}, {"C B", "C R:G B"}},
        {"gi_minus_env", {"C R:D R:D L", "C R:D O"}, {"C R:D B", "C R:D L"}},
        {"emissive_and_gi", {"C O", "C R:D O"}, {"C R:G O", "C L"}},
        {"lighting_through_refraction", {"C T:S R:D L", "C T:G T:S R:D L"}, {"C R:D L"}},
        {"sss_direct", {"C T:D L", "C T:D T:D L"}, {"C T:D R:D L"}},
        {"sss_behind_specular", {"C R:S T:D R:D L"}, {"C T:D R:D L"}},
        {"coat", {"C R:G:lobe=coat L"}, {"C R:G L", "C R:G:lobe=coat R:D L"}},
        {"coat_indirect", {"C R:G:lobe=coat R:D L"}, {"C R:G:lobe=coat L"}},
        {"sheen", {"C R:G:lobe=sheen L"}, {"C R:G:lobe=coat L"}},
        {"sheen_indirect", {"C R:S:lobe=sheen R:D L"}, {"C R:G:lobe=sheen L"}},
        {"beauty_no_coat", {"C R:D L", "C R:D R:G:lobe=coat L"}, {"C R:G:lobe=coat L"}},
    };
    return kExpectations;
}

TEST(MatchTablePresets, EveryPresetCompilesAndMatches) {
    ASSERT_FALSE(lpe::presets().empty());
    for (const lpe::Preset& preset : lpe::presets()) {
        SCOPED_TRACE(std::string(preset.name) + " = " + std::string(preset.expression));
        const lpe::Expected<lpe::CompiledExpression> compiled =
            lpe::CompiledExpression::compile(preset.expression);
        ASSERT_TRUE(compiled.has_value()) << join_errors(compiled.errors());

        const PresetExpectation* expectation = nullptr;
        for (const PresetExpectation& e : preset_expectations()) {
            if (e.name == preset.name) {
                expectation = &e;
            }
        }
        ASSERT_NE(expectation, nullptr) << "no expected paths for this preset: add some";
        ASSERT_FALSE(expectation->accepted.empty());
        for (const char* text : expectation->accepted) {
            const lpe::Expected<lpe::Path> path = lpe::parse_path(text);
            ASSERT_TRUE(path.has_value()) << text << ": " << join_errors(path.errors());
            EXPECT_TRUE(compiled->matches(*path)) << "should match " << text;
        }
        for (const char* text : expectation->rejected) {
            const lpe::Expected<lpe::Path> path = lpe::parse_path(text);
            ASSERT_TRUE(path.has_value()) << text << ": " << join_errors(path.errors());
            EXPECT_FALSE(compiled->matches(*path)) << "should not match " << text;
        }
    }
}

// Every preset's expression also has explicit rows in the table above.
TEST(MatchTablePresets, EveryPresetExpressionHasRows) {
    for (const lpe::Preset& preset : lpe::presets()) {
        bool accepted = false;
        bool rejected = false;
        for (const MatchRow& row : kRows) {
            if (preset.expression == row.expression) {
                (row.matches ? accepted : rejected) = true;
            }
        }
        EXPECT_TRUE(accepted) << preset.name << " (" << preset.expression
                              << ") has no matching row";
        EXPECT_TRUE(rejected || preset.expression == "C.*")
            << preset.name << " (" << preset.expression << ") has no rejecting row";
    }
}

}  // namespace
