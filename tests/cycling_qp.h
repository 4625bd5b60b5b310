// A convex QP of 3 variables and 6 two-sided rows, min g'd + 1/2 d' diag(h)
// d subject to c_lower <= c + J d <= c_upper, from a seeded random battery:
// from the prediction "no row active" the shortcut's repairs cycle, and a
// block solve of the rows they changed settles it. sqp_qp_solver_test.cc
// solves it as one QP, sqp_solver_test.cc as an NLP.
#ifndef WALKOPT_TESTS_CYCLING_QP_H_
#define WALKOPT_TESTS_CYCLING_QP_H_

namespace walkopt {
namespace cycling_qp {

constexpr int kN = 3;
constexpr int kM = 6;
constexpr double kG[kN] = {0.89204184551127952, -0.63724146259789305,
                           -0.84828191706994005};
constexpr double kH[kN] = {0.92028336327160498, 0.88959653946288264,
                           0.97572508357326648};
constexpr double kC[kM] = {0.042205462427271787, -0.26613951099895122,
                           -0.16565181337658502, -0.013471939515032528,
                           0.26890558570884443,  0.12523952331397906};
constexpr double kJ[kM][kN] = {
    {0.69338492269301, 0.47273841685099649, 0.26086817656423933},
    {-0.20837710034716883, -0.20873768779876944, 0.25564902728040928},
    {0.13388992665717558, -0.62116925541156465, 0.27377696997942302},
    {-0.84528263832174633, -0.51813251624928336, -0.193427701821412},
    {-0.79745730222387479, 0.48604281996113818, 0.59279308240913053},
    {-0.4347856564842284, -0.79698583980508686, -0.54128630165431368}};
constexpr double kCLower[kM] = {-0.53017132387486954, -0.69493698027508843,
                                -0.69404944821125891, -0.36744953601389013,
                                -0.48753146501616001, -0.33888998194804038};
constexpr double kCUpper[kM] = {0.26227160588849052, 0.34434514603148753,
                                0.47806855339386273, 0.50299934973211191,
                                0.43779130633761915, 0.41296343451679235};

}  // namespace cycling_qp
}  // namespace walkopt

#endif  // WALKOPT_TESTS_CYCLING_QP_H_
