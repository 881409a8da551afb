// DOP853 with Hairer's step-size control (DOP853 defaults: safety 0.9, step ratio in [1/3, 6],
// no PI term) and his 7th-order dense output. Coefficients as in Hairer's dop853.f (the same
// digits as scipy.integrate's dop853_coefficients.py).

#include "integrate/dop853.h"

#include "integrate/adaptive_rk.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace geodesic::internal {
namespace {

using Eigen::VectorXd;

// clang-format off
constexpr double kC[16] = {0.0, 0.526001519587677318785587544488e-01, 0.789002279381515978178381316732e-01, 0.118350341907227396726757197510, 0.281649658092772603273242802490, 0.333333333333333333333333333333, 0.25, 0.307692307692307692307692307692, 0.651282051282051282051282051282, 0.6, 0.857142857142857142857142857142, 1.0, 1.0, 0.1, 0.2, 0.777777777777777777777777777778};
// Nonzero a_ij of the 16 stages (12 of the step, the 13th gives the weights b, 14-16 the dense output).
struct Coef { int j; double a; };
constexpr Coef kA[16][12] = {
    {{-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 5.26001519587677318785587544488e-2}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 1.97250569845378994544595329183e-2}, {1, 5.91751709536136983633785987549e-2}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 2.95875854768068491816892993775e-2}, {2, 8.87627564304205475450678981324e-2}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 2.41365134159266685502369798665e-1}, {2, -8.84549479328286085344864962717e-1}, {3, 9.24834003261792003115737966543e-1}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 3.7037037037037037037037037037e-2}, {3, 1.70828608729473871279604482173e-1}, {4, 1.25467687566822425016691814123e-1}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 3.7109375e-2}, {3, 1.70252211019544039314978060272e-1}, {4, 6.02165389804559606850219397283e-2}, {5, -1.7578125e-2}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 3.70920001185047927108779319836e-2}, {3, 1.70383925712239993810214054705e-1}, {4, 1.07262030446373284651809199168e-1}, {5, -1.53194377486244017527936158236e-2}, {6, 8.27378916381402288758473766002e-3}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 6.24110958716075717114429577812e-1}, {3, -3.36089262944694129406857109825}, {4, -8.68219346841726006818189891453e-1}, {5, 2.75920996994467083049415600797e1}, {6, 2.01540675504778934086186788979e1}, {7, -4.34898841810699588477366255144e1}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 4.77662536438264365890433908527e-1}, {3, -2.48811461997166764192642586468}, {4, -5.90290826836842996371446475743e-1}, {5, 2.12300514481811942347288949897e1}, {6, 1.52792336328824235832596922938e1}, {7, -3.32882109689848629194453265587e1}, {8, -2.03312017085086261358222928593e-2}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, -9.3714243008598732571704021658e-1}, {3, 5.18637242884406370830023853209}, {4, 1.09143734899672957818500254654}, {5, -8.14978701074692612513997267357}, {6, -1.85200656599969598641566180701e1}, {7, 2.27394870993505042818970056734e1}, {8, 2.49360555267965238987089396762}, {9, -3.0467644718982195003823669022}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 2.27331014751653820792359768449}, {3, -1.05344954667372501984066689879e1}, {4, -2.00087205822486249909675718444}, {5, -1.79589318631187989172765950534e1}, {6, 2.79488845294199600508499808837e1}, {7, -2.85899827713502369474065508674}, {8, -8.87285693353062954433549289258}, {9, 1.23605671757943030647266201528e1}, {10, 6.43392746015763530355970484046e-1}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 5.42937341165687622380535766363e-2}, {5, 4.45031289275240888144113950566}, {6, 1.89151789931450038304281599044}, {7, -5.8012039600105847814672114227}, {8, 3.1116436695781989440891606237e-1}, {9, -1.52160949662516078556178806805e-1}, {10, 2.01365400804030348374776537501e-1}, {11, 4.47106157277725905176885569043e-2}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 5.61675022830479523392909219681e-2}, {6, 2.53500210216624811088794765333e-1}, {7, -2.46239037470802489917441475441e-1}, {8, -1.24191423263816360469010140626e-1}, {9, 1.5329179827876569731206322685e-1}, {10, 8.20105229563468988491666602057e-3}, {11, 7.56789766054569976138603589584e-3}, {12, -8.298e-3}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, 3.18346481635021405060768473261e-2}, {5, 2.83009096723667755288322961402e-2}, {6, 5.35419883074385676223797384372e-2}, {7, -5.49237485713909884646569340306e-2}, {10, -1.08347328697249322858509316994e-4}, {11, 3.82571090835658412954920192323e-4}, {12, -3.40465008687404560802977114492e-4}, {13, 1.41312443674632500278074618366e-1}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
    {{0, -4.28896301583791923408573538692e-1}, {5, -4.69762141536116384314449447206}, {6, 7.68342119606259904184240953878}, {7, 4.06898981839711007970213554331}, {8, 3.56727187455281109270669543021e-1}, {12, -1.39902416515901462129418009734e-3}, {13, 2.9475147891527723389556272149}, {14, -9.15095847217987001081870187138}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}, {-1, 0.0}},
};
constexpr double kE5[13] = {0.1312004499419488073250102996e-1, 0.0, 0.0, 0.0, 0.0, -0.1225156446376204440720569753e+1, -0.4957589496572501915214079952, 0.1664377182454986536961530415e+1, -0.3503288487499736816886487290, 0.3341791187130174790297318841, 0.8192320648511571246570742613e-1, -0.2235530786388629525884427845e-1, 0.0};
// E3 = b - (bhh at 0, 8, 11), b = A[12].
constexpr double kBhh[3][2] = {{0, 0.244094488188976377952755905512}, {8, 0.733846688281611857341361741547}, {11, 0.220588235294117647058823529412e-1}};
constexpr double kD[4][16] = {
    {-0.84289382761090128651353491142e+1, 0.0, 0.0, 0.0, 0.0, 0.56671495351937776962531783590, -0.30689499459498916912797304727e+1, 0.23846676565120698287728149680e+1, 0.21170345824450282767155149946e+1, -0.87139158377797299206789907490, 0.22404374302607882758541771650e+1, 0.63157877876946881815570249290, -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e+2, -0.91946323924783554000451984436e+1, -0.44360363875948939664310572000e+1},
    {0.10427508642579134603413151009e+2, 0.0, 0.0, 0.0, 0.0, 0.24228349177525818288430175319e+3, 0.16520045171727028198505394887e+3, -0.37454675472269020279518312152e+3, -0.22113666853125306036270938578e+2, 0.77334326684722638389603898808e+1, -0.30674084731089398182061213626e+2, -0.93321305264302278729567221706e+1, 0.15697238121770843886131091075e+2, -0.31139403219565177677282850411e+2, -0.93529243588444783865713862664e+1, 0.35816841486394083752465898540e+2},
    {0.19985053242002433820987653617e+2, 0.0, 0.0, 0.0, 0.0, -0.38703730874935176555105901742e+3, -0.18917813819516756882830838328e+3, 0.52780815920542364900561016686e+3, -0.11573902539959630126141871134e+2, 0.68812326946963000169666922661e+1, -0.10006050966910838403183860980e+1, 0.77771377980534432092869265740, -0.27782057523535084065932004339e+1, -0.60196695231264120758267380846e+2, 0.84320405506677161018159903784e+2, 0.11992291136182789328035130030e+2},
    {-0.25693933462703749003312586129e+2, 0.0, 0.0, 0.0, 0.0, -0.15418974869023643374053993627e+3, -0.23152937917604549567536039109e+3, 0.35763911791061412378285349910e+3, 0.93405324183624310003907691704e+2, -0.37458323136451633156875139351e+2, 0.10409964950896230045147246184e+3, 0.29840293426660503123344363579e+2, -0.43533456590011143754432175058e+2, 0.96324553959188282948394950600e+2, -0.39177261675615439165231486172e+2, -0.14972683625798562581422125276e+3},
};
// clang-format on

constexpr int kStages = 12;

using StageArray = std::array<VectorXd, 16>;

// y + h Σ_j a_sj K_j for stage s.
void StageInput(int s, const VectorXd& y, double h, const StageArray& k, VectorXd* out) {
  *out = y;
  for (const Coef& c : kA[s]) {
    if (c.j < 0) break;
    out->noalias() += (h * c.a) * k[static_cast<size_t>(c.j)];
  }
}

// Stages 1..11 from k[0] = f(t, y), the 8th-order solution y1 and k[12] = f(t + h, y1).
bool TakeStep(const OdeRhs& f, double t, const VectorXd& y, double h, StageArray* k, VectorXd* y1,
              VectorXd* ytmp, long* counter) {
  for (int s = 1; s < kStages; ++s) {
    StageInput(s, y, h, *k, ytmp);
    if (!EvaluateStage(f, t + kC[s] * h, *ytmp, &(*k)[static_cast<size_t>(s)], counter)) {
      return false;
    }
  }
  StageInput(kStages, y, h, *k, y1);  // row 12 holds the weights b
  return EvaluateStage(f, t + h, *y1, &(*k)[kStages], counter);
}

// Hairer's error norm: the 5th-order estimate, damped by the 3rd-order one.
double ErrorNorm(const StageArray& k, const VectorXd& y0, const VectorXd& y1, double h, double rtol,
                 double atol, long components, VectorXd* e5, VectorXd* e3) {
  e5->setZero(y0.size());
  for (int j = 0; j <= kStages; ++j) {
    if (kE5[j] != 0.0) e5->noalias() += kE5[j] * k[static_cast<size_t>(j)];
  }
  // e3 = Σ (b_j − bhh_j) k_j: b from row 12 of kA, minus the three bhh corrections.
  e3->setZero(y0.size());
  for (const Coef& c : kA[kStages]) {
    if (c.j < 0) break;
    e3->noalias() += c.a * k[static_cast<size_t>(c.j)];
  }
  for (const auto& [j, b] : kBhh) e3->noalias() -= b * k[static_cast<size_t>(j)];
  double s5 = 0.0, s3 = 0.0;
  const Eigen::Index n = components > 0 ? std::min<Eigen::Index>(components, y0.size()) : y0.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sk = atol + rtol * std::max(std::abs(y0[i]), std::abs(y1[i]));
    const double a = (*e5)[i] / sk, b = (*e3)[i] / sk;
    s5 += a * a;
    s3 += b * b;
  }
  if (s5 == 0.0 && s3 == 0.0) return 0.0;
  const double deno = s5 + 0.01 * s3;
  return std::abs(h) * s5 / std::sqrt(deno * static_cast<double>(std::max<Eigen::Index>(n, 1)));
}

class DenseStep final : public Dopri5Step {
 public:
  const OdeRhs* f = nullptr;
  long* rhs_evaluations = nullptr;
  const StageArray* k = nullptr;
  const VectorXd* y0 = nullptr;
  const VectorXd* y1 = nullptr;

  void Reset() { ready_ = false; }

  VectorXd Interpolate(double t) const override {
    const double h = t1 - t0;
    if (!(h > 0.0)) return *y0;
    if (!ready_) Prepare(h);
    const double x = (t - t0) / h;
    VectorXd y = VectorXd::Zero(y0->size());
    for (int i = 6; i >= 0; --i) {
      y += poly_[static_cast<size_t>(i)];
      y *= (6 - i) % 2 == 0 ? x : 1.0 - x;
    }
    return y + *y0;
  }

 private:
  void Prepare(double h) const {
    StageArray& kk = extended_;
    for (int j = 0; j <= kStages; ++j) kk[static_cast<size_t>(j)] = (*k)[static_cast<size_t>(j)];
    VectorXd tmp;
    for (int s = kStages + 1; s < 16; ++s) {
      StageInput(s, *y0, h, kk, &tmp);
      if (!EvaluateStage(*f, t0 + kC[s] * h, tmp, &kk[static_cast<size_t>(s)], rhs_evaluations)) {
        // The extra stages failed (singular metric inside the step): cubic Hermite instead.
        kk[static_cast<size_t>(s)].setZero(y0->size());
        hermite_only_ = true;
      }
    }
    const VectorXd dy = *y1 - *y0;
    poly_[0] = dy;
    poly_[1] = h * kk[0] - dy;
    poly_[2] = 2.0 * dy - h * (kk[kStages] + kk[0]);
    for (size_t i = 0; i < 4; ++i) {
      poly_[3 + i].setZero(y0->size());
      if (hermite_only_) continue;
      for (size_t j = 0; j < 16; ++j) {
        if (kD[i][j] != 0.0) poly_[3 + i].noalias() += (h * kD[i][j]) * kk[j];
      }
    }
    ready_ = true;
  }

  mutable bool ready_ = false;
  mutable bool hermite_only_ = false;
  mutable StageArray extended_;
  mutable std::array<VectorXd, 7> poly_;
};

// The method for the shared step loop (adaptive_rk.h), with DOP853's controller (safety 0.9,
// step ratio in [1/3, 6], no PI term).
class Dop853Method {
 public:
  static constexpr StepSizeControl kControl = {.safety = 0.9,
                                               .fac_min = 1.0 / 3.0,
                                               .fac_max = 6.0,
                                               .expo = 1.0 / 8.0,
                                               .beta = 0.0,
                                               .hinit_exponent = 1.0 / 8.0};

  Dop853Method(const OdeRhs& f, Eigen::Index n)
      : f_(f), y1_(n), ytmp_(n), e5_(n), e3_(n), y_start_(n) {
    for (VectorXd& v : k_) v.resize(n);
    dense_.f = &f_;
    dense_.k = &k_;
    dense_.y0 = &y_start_;
    dense_.y1 = &y1_;
  }

  VectorXd& Slope() { return k_[0]; }
  const VectorXd& Solution() const { return y1_; }

  bool Step(double t, const VectorXd& y, double h, long* rhs_evaluations) {
    dense_.rhs_evaluations = rhs_evaluations;  // the dense output's extra stages count there too
    return TakeStep(f_, t, y, h, &k_, &y1_, &ytmp_, rhs_evaluations);
  }

  double Error(const VectorXd& y, double h, double rtol, double atol, long components) {
    return ErrorNorm(k_, y, y1_, h, rtol, atol, components, &e5_, &e3_);
  }

  const Dopri5Step& Dense(double t, double t_new, const VectorXd& y) {
    y_start_ = y;
    dense_.t0 = t;
    dense_.t1 = t_new;
    dense_.Reset();
    return dense_;
  }

  void Advance(VectorXd* y) {
    k_[0].swap(k_[kStages]);  // FSAL
    y->swap(y1_);
  }

 private:
  const OdeRhs& f_;
  StageArray k_;
  VectorXd y1_, ytmp_, e5_, e3_, y_start_;
  DenseStep dense_;
};
}  // namespace

Dopri5Result IntegrateDop853(const OdeRhs& f, double t0, const Eigen::VectorXd& y0, double t_final,
                             const Dopri5Options& options, const StepObserver& observer) {
  Dop853Method method(f, y0.size());
  return IntegrateAdaptive(method, f, t0, y0, t_final, options, observer);
}

}  // namespace geodesic::internal
