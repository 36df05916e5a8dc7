//! Compile-fail tests of `ga::algebra!`: each file of `tests/ui/` is a mistake a
//! user can make, and its `.stderr` snapshot is the message the macro gives, which
//! must point at the offending token and say what to write instead.
//!
//! Regenerate the snapshots with `TRYBUILD=overwrite cargo test --test macro_errors`.

#[test]
fn macro_errors() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}

/// Regression test of a bug found here (fixed): no `exp` was generated for a general
/// bivector type of a 5-dimensional algebra (the conformal `PointPair`, all ten
/// bivectors). The check that `B β` stays in the type's blades (`b_beta`) treats
/// `β = ⟨B²⟩₄` as independent symbols, so the grade-4 part of `B β` looks non-zero;
/// it vanishes identically once `β` is `⟨B²⟩₄` (B commutes with B², and the
/// commutator part of a bivector times a 4-vector is its grade-4 part). Fix: keep
/// only the grade-2 part of `B β` (or substitute β's polynomial before the check).
#[test]
fn point_pair_exp() {
    let t = trybuild::TestCases::new();
    t.pass("tests/ui/pass/point_pair_exp.rs");
}
