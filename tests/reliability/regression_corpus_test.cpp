// The regression corpus of hostile and careless input (tests/data/regression, docs/reliability.md):
// each input must end in exit status 1 with a located message (FILE:LINE:COL, or the option named),
// within bounded time and memory. The bounds are enforced from outside: `timeout` kills a run
// after kSeconds and `ulimit -v` caps its address space, so a hang or a runaway allocation fails
// the test instead of the machine.
#include "../support/run_cli.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;  // ASan reserves terabytes of shadow: no ulimit -v
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// Every case is a parse-time or first-step error: 30 s is generous on a loaded 2-core machine
// (each finishes in well under a second alone), and 2 GiB is three times the compile of the
// largest example.
constexpr int kSeconds = 30;
constexpr long kKibibytes = 2L << 20;

const std::string kData = std::string(KANEDYN_SOURCE_DIR) + "/tests/data/regression/";
const std::string kExamples = std::string(KANEDYN_SOURCE_DIR) + "/examples/";
const std::string kUntrusted = std::string(KANEDYN_SOURCE_DIR) + "/tests/data/untrusted/";

kanedyn::testing_support::CliRun run_bounded(const std::string& args) {
  const std::string limit = kAddressSanitizer ? "" : "ulimit -v " + std::to_string(kKibibytes) + "; ";
  return kanedyn::testing_support::run_shell("sh -c '" + limit + "exec timeout -s KILL " + std::to_string(kSeconds) +
                                             " " + KANEDYN_CLI + " " + args + "'");
}

struct Case {
  std::string args;     // command line after `kanedyn`; {D} the corpus, {E} examples/, {U} tests/data/untrusted/
  std::string located;  // regex the message must match: its location and the gist of the error
};

std::string expand(std::string s) {
  for (const auto& [key, value] : {std::pair{std::string("{D}"), kData}, std::pair{std::string("{E}"), kExamples},
                                   std::pair{std::string("{U}"), kUntrusted}})
    for (std::size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

class Corpus : public ::testing::TestWithParam<Case> {};

TEST_P(Corpus, EndsInALocatedErrorWithinBounds) {
  const Case& c = GetParam();
  const auto r = run_bounded(expand(c.args));
  EXPECT_EQ(r.status, 1) << c.args << "\n" << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(c.located))) << c.args << "\nexpected /" << c.located << "/ in\n"
                                                               << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
}

const std::string kAt = R"(\.(yaml|txt):[0-9]+:[0-9]+: error: .*)";  // FILE:LINE:COL, then the gist

INSTANTIATE_TEST_SUITE_P(
    Reproducers, Corpus,
    ::testing::Values(
        // Memory safety: an empty parent, and nesting that overflowed the parser's stack.
        Case{"equations {D}frame_empty_parent.yaml",
             "frame_empty_parent" + kAt + "frame 'A' parent must name a frame, got an empty value"},
        Case{"equations {D}fuzz_crash_empty_parent_orig.yaml", "fuzz_crash_empty_parent_orig" + kAt + ".*empty value"},
        Case{"simulate {D}expr_paren_3e4.yaml", "expr_paren_3e4" + kAt + "expression nested deeper than 200"},
        Case{"simulate {D}expr_unary_1e5.yaml",
             "expr_unary_1e5" + kAt + "expression of 100002 characters exceeds the limit"},
        Case{"simulate {D}expr_sin_nest_1e4.yaml", "expr_sin_nest_1e4" + kAt + "expression nested deeper than 200"},
        Case{"simulate {D}expr_sin_nest_3e3.yaml", "expr_sin_nest_3e3" + kAt + "expression nested deeper than 200"},
        Case{"attitude {D}att_dist_expr_paren.yaml",
             "att_dist_expr_paren" + kAt + "characters exceeds the limit of 100000"},
        Case{"optimize {E}fourbar.yaml --minimize \"$(cat {D}objective_paren_3e4.txt)\" --over q1=0:0.5",
             "--minimize.*expression nested deeper than 200"},
        // Unbounded time or memory from a tiny input.
        Case{"simulate {D}expr_tower7.yaml", "expr_tower7" + kAt + "constant power is outside the double range"},
        Case{"simulate {D}expr_bigint_pow.yaml",
             "expr_bigint_pow" + kAt + "constant power is outside the double range"},
        Case{"simulate {D}mass_tower.yaml", "mass_tower" + kAt + "constant power is outside the double range"},
        Case{"simulate {D}defs_bomb2_20.yaml", "defs_bomb2_20" + kAt + "expands to more than 20000 terms"},
        Case{"simulate {D}sim_rk4_step_tiny.yaml", "sim_rk4_step_tiny" + kAt + "exceeds the limit of 10\\^9"},
        Case{"simulate {D}sim_dur_1e12_out.yaml", "sim_dur_1e12_out" + kAt + "exceeds the limit of 10\\^7"},
        Case{"impulse /dev/zero", "/dev/zero:1:1: error: model file is larger than the limit of 16 MiB"},
        // Non-finite values.
        Case{"attitude {D}att_step_tiny.yaml", "att_step_tiny" + kAt + "beyond the limit of 1e\\+07"},
        Case{"attitude {D}att_dist_expr_sqrtneg.yaml", "att_dist_expr_sqrtneg" + kAt + "is not finite at t = 0"},
        // Constant arithmetic that used to escape as "internal error".
        Case{"simulate {D}expr_divzero_const.yaml", "expr_divzero_const" + kAt + "division by zero"},
        Case{"simulate {D}expr_1e400.yaml", "expr_1e400" + kAt + "beyond the double range"},
        // Found by fuzz_expression (ASan's leak check): GiNaC leaked the power whose evaluation threw.
        Case{"simulate {D}fuzz_leak_zero_pow_zero.yaml", "fuzz_leak_zero_pow_zero" + kAt + "0\\^0 is undefined"},
        // Found by fuzz_options: 0^R in an objective; its derivative threw GiNaC's "power::eval():
        // division by zero" past every handler. 0 to a power that is not a number is refused.
        Case{"optimize {E}fourbar.yaml --minimize \"u1/1-0^R-1^  u4\" --over q1=0:0.5",
             "--minimize.*0 to a power that is not a number"},
        Case{"simulate {D}zero_pow_symbol.yaml", "zero_pow_symbol" + kAt + "0 to a power that is not a number"},
        // Found by fuzz_options (ASan's leak check, a campaign): atan(1) is pi/4, and GiNaC raised
        // its 1/4 to the power exactly, threw inside CLN and leaked.
        Case{"optimize {E}fourbar.yaml --minimize \"atan(1)^333333333333333333333333333333333333333333333\" "
             "--over q1=0:0.5",
             "--minimize.*constant power is outside the double range \\(about 2\\^-6.67e\\+44\\)"},
        // Found by fuzz_expression (the 60 s smoke): abs of a tower of powers, whose sign GiNaC tests
        // in time exponential in the tower's height.
        Case{"simulate {D}fuzz_timeout_abs_power_tower.yaml",
             "fuzz_timeout_abs_power_tower" + kAt + "powers nested more than 10 deep"},
        // abs took the real parts of the exponents inside it, expanding (a + i b)^21222.
        Case{"simulate {D}fuzz_timeout_abs_real_part.yaml",
             "fuzz_timeout_abs_real_part" + kAt + "unexpected '2' after a complete expression"},
        // (-1)^6.0 is complex; its complex exponent escaped the range test of constant powers.
        Case{"simulate {D}fuzz_oom_complex_exponent.yaml",
             "fuzz_oom_complex_exponent" + kAt + "a negative number to a power that is not an integer"},
        // A position that overflows at the state was reported as a singular mass matrix.
        Case{"simulate {D}derivative_overflow.yaml", "error: at t = 0 the mass matrix is not finite \\(Q\\[u1, u1\\]"},
        Case{"equations {D}fuzz_internal_divzero.yaml",
             "fuzz_internal_divzero" + kAt + "key 'description' is given twice"},
        Case{"impulse {D}imp_normal_zero.yaml", "imp_normal_zero" + kAt + "impact 'R': the normal is zero"},
        Case{"impulse {E}fourbar.yaml --set m1=1e-320", "--set m1: 1e-320 is below the smallest normal double"},
        Case{"attitude {E}attitude/pd_vs_pi.yaml --monte-carlo 1000000000",
             "Monte Carlo runs: 1000000000 given, expected 1 to 100000"},
        Case{"attitude {E}attitude/pd_vs_pi.yaml --monte-carlo 0", "Monte Carlo runs: 0 given, expected 1 to 100000"},
        // Gimbal lock: q' = W u singular at the state, refused at the speeds' line by every command
        // (the impulse was 4.0595 for the exact 4.677865; a run ended 0, 1 or hung, run to run).
        Case{"impulse {E}rigid_body_ground.yaml --set a2=1.5707963267948966",
             "rigid_body_ground.yaml:18:[0-9]+: error: at this state the speeds u4 u5 u6 do not determine the rates "
             "of a1 = 0.3 a2 = 1.5708 a3 = 0.7: q' = W u is singular there \\(pivot ratio of W [0-9.e+-]+, below "
             "1e-08; .*gimbal lock"},
        Case{"simulate {U}gimbal_body123_lock.yaml", "gimbal_body123_lock.yaml:6:[0-9]+: error: at this state"},
        Case{"simulate {U}gimbal_body313_lock.yaml", "gimbal_body313_lock.yaml:6:[0-9]+: error: at this state"},
        Case{"impulse {U}gimbal_body313_lock.yaml", "gimbal_body313_lock.yaml:6:[0-9]+: error: at this state"},
        // A mistyped command: the word and the nearest command, not "A subcommand is required".
        Case{"impulses {E}fourbar.yaml", "unknown command 'impulses'; did you mean 'impulse'\\?"},
        // CLI11's own errors end in status 1 too (they used to exit 105, 106, ...).
        Case{"impulse {E}fourbar.yaml --method nonesuch", "--method: nonesuch not in"},
        Case{"sweep {E}fourbar.yaml --vary q1=0:1:10 --threads 0", "--threads: Value 0 not in range"},
        Case{"equations {D}fuzz_internal_underflow.yaml", "fuzz_internal_underflow" + kAt + "smallest normal double"},
        Case{"impulse {D}imp_normal_tiny.yaml", "imp_normal_tiny" + kAt + "smallest normal double"},
        // Silently ignored input.
        Case{"simulate {D}dup_toplevel.yaml", "dup_toplevel" + kAt + "key 'coordinates' is given twice"},
        Case{"impulse {D}imp_dupkey.yaml", "imp_dupkey" + kAt + "key 'restitution' is given twice"},
        // Keys given twice in the mappings keyed by the user's names (found by fuzz_model: the
        // rigid body's state listed u5 twice and lost its u4 to it, exit status 0).
        Case{"impulse {D}dup_state_speed.yaml", "dup_state_speed" + kAt + "key 'u4' is given twice in one mapping"},
        Case{"impulse {D}dup_parameter.yaml", "dup_parameter" + kAt + "'m1' is already defined as a parameter"},
        Case{"impulse {D}dup_point.yaml", "dup_point" + kAt + "key 'P2' is given twice in one mapping"},
        Case{"impulse {D}fuzz_dup_state_speed_rigid_body.yaml",
             "fuzz_dup_state_speed_rigid_body" + kAt + "key 'u5' is given twice in one mapping"},
        Case{"simulate {E}pendulum.yaml --csv /dev/full", "--csv: writing '/dev/full' failed \\(device full"},
        Case{"impulse {E}fourbar.yaml --set u2=1", "--set u2: 'u2' is a dependent speed .*set those instead"},
        Case{"equations {E}pendulum.yaml --set q1=1", "--set q1=1: equations prints the equations symbolically"},
        // Non-finite or unphysical values reached from the command line, after the loader's checks.
        Case{"impulse {E}fourbar.yaml --set u4=1e308 --json",
             "the result is not finite: speed u1 after = inf; .*\\(inputs given: --set u4=1e308\\)"},
        Case{"sensitivity {E}fourbar.yaml --set u4=1e308", "the result is not finite: .*--set u4=1e308"},
        Case{"sweep {E}fourbar.yaml --vary u4=0:1e308:3",
             "sweep at point 1 \\(u4 = 5e\\+307\\): the result is not finite"},
        Case{"sweep {E}fourbar.yaml --vary m1=-1:1:3",
             "--vary m1 = -1: mass of particle 'P1' must be positive, got -1"},
        Case{"optimize {E}fourbar.yaml --minimize energy_lost --over m1=-5:1",
             "--over m1 = -5: mass of particle 'P1' must be positive, got -5"},
        Case{"simulate {D}l0_force.yaml", "at t = 0 the mass matrix is singular: speeds u1 move no mass"},
        Case{"attitude {D}att_step_big.yaml", "att_step_big" + kAt + "step 50 s exceeds the RK4 stability bound"},
        // Issue 30 (c): unclear or misleading messages.
        // Output paths: an empty one wrote nothing and said nothing (exit 0); two outputs on one
        // path overwrote each other; a missing folder or a plot's extension failed after the run.
        // The check comes before the model is read: a missing model is not what is reported.
        Case{"simulate {E}pendulum.yaml --csv \"\"", "--csv: the path is empty, expected a file name"},
        Case{"simulate {E}pendulum.yaml --html \"\"", "--html: the path is empty"},
        Case{"simulate {E}pendulum.yaml --plot \"\"", "--plot: the path is empty"},
        Case{"codegen {E}pendulum.yaml -o \"\"", "--output: the path is empty"},
        Case{"sweep {E}fourbar.yaml --vary q1=0:1:3 --csv \"\"", "--csv: the path is empty"},
        Case{"simulate {E}pendulum.yaml --csv /tmp/kanedyn-same-path.csv --html /tmp/./kanedyn-same-path.csv",
             "--html: '/tmp/./kanedyn-same-path.csv' is also the --csv file, and one would overwrite the other"},
        Case{"simulate {D}no_such_model.yaml --html {D}no_such_folder/x.html",
             "--html: cannot write '.*no_such_folder/x.html': the folder '.*no_such_folder' does not exist"},
        Case{"simulate {D}no_such_model.yaml --plot x.pdf", "--plot: plot file 'x.pdf' must end in .svg or .png"},
        Case{"impulse {E}fourbar.yaml --html {D}", "--html: '.*regression/' is a directory, expected a file name"},
        Case{"simulate {E}pendulum.yaml --signals q1", "--signals chooses the signals of --plot and --html"},
        // A name given twice was reported as unknown ("did you mean 'm3'?").
        Case{"impulse {E}fourbar.yaml --set m3=1 --set m3=7",
             "--set m3: 'm3' is given twice \\(m3=1 and m3=7\\); give each name once"},
        // A directory and an empty file were both "a model file must be a YAML mapping of sections".
        Case{"impulse {D}", "regression/: error: is a directory, expected a model file"},
        Case{"impulse {D}empty_model.yaml", "empty_model.yaml:1:1: error: model file is empty"},
        // The limit of COUNT was hidden behind "must be a whole number of grid points".
        Case{"sweep {E}fourbar.yaml --vary q1=0:1:20000000", "COUNT 20000000 exceeds the limit of 10\\^7 grid points"},
        // Dependent activated rows that disagree (u2 = 0, u2 = 1) were called redundant.
        Case{"impulse {D}activated_conflict.yaml",
             "activated_conflict" + kAt +
                 "the constraints are inconsistent at this configuration: lock, drive contradict "
                 "each other .* no motion satisfies all of them"},
        // A key over YAML's 1024 characters was yaml-cpp's "illegal map value".
        Case{"impulse {D}long_key.yaml",
             "long_key.yaml:3:3: error: YAML syntax: a key of 1100 characters; YAML reads a "
             "key \\(NAME: value\\) of at most 1024 characters"},
        Case{"impulse {E}fourbar.yaml --set m3=nan", "--set m3: expected a finite number, got 'nan'"}));

}  // namespace
