// Runs the LAMMPS-free law of USER-LUBROUGH (lubrough_law.h) on a scripted two-sphere history so
// that an independent implementation (tools/lubrough/law.py) can be compared with it step by step.
//
// stdin line 1: key=value tokens: eta a kn keps hc theta dt kt mu contact fric lubt
// then one line per step: un undot vtx vty   (the first line is the first step of a new pair)
// stdout per step: u q F_lub F_con Ftc_x Ftc_y Ftl_x Ftl_y nsub fallback
// Normal fixed along z; forces on sphere i, normal force positive = repulsive.

#include "lubrough_law.h"

#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

using namespace LubRough;

int main()
{
  std::string line;
  if (!std::getline(std::cin, line)) {
    std::cerr << "law_driver: missing parameter line\n";
    return 2;
  }
  std::map<std::string, double> par;
  std::istringstream ps(line);
  std::string tok;
  while (ps >> tok) {
    const auto eq = tok.find('=');
    if (eq == std::string::npos) {
      std::cerr << "law_driver: bad token '" << tok << "'\n";
      return 2;
    }
    par[tok.substr(0, eq)] = std::stod(tok.substr(eq + 1));
  }
  for (const char *k :
       {"eta", "a", "kn", "keps", "hc", "theta", "dt", "kt", "mu", "contact", "fric", "lubt"})
    if (!par.count(k)) {
      std::cerr << "law_driver: missing parameter " << k << "\n";
      return 2;
    }

  const bool contact = par["contact"] != 0.0, fric = (par["fric"] != 0.0) && contact,
             lubt = par["lubt"] != 0.0;
  NormalParams np;
  np.nu = squeeze_coeff(par["eta"], par["a"]);
  np.kn = par["kn"];
  np.keps = contact ? par["keps"] : 0.0;
  np.hc = par["hc"];
  np.theta = par["theta"];
  np.umin = GAP_FLOOR * np.hc;
  const double dt = par["dt"], kt = par["kt"], mu = par["mu"], eta = par["eta"], a = par["a"];

  NormalState s{0.0, 0.0};
  Vec3 ft{0.0, 0.0, 0.0};
  const Vec3 n{0.0, 0.0, 1.0};
  bool first = true;
  while (std::getline(std::cin, line)) {
    std::istringstream ls(line);
    double un, undot, vx, vy;
    if (!(ls >> un >> undot >> vx >> vy)) continue;
    NormalStats st{1, 0, 0};
    double flub = 0.0, fcon = 0.0;
    if (first) {
      s = normal_first(np, un, undot);
    } else {
      st = normal_step(np, un, dt, s);
      fcon = normal_contact_force(np, s);
      flub = normal_lub_force(s);
    }
    const bool incontact = contact && s.u < np.hc;
    const double nut = lubt ? tangential_coeff(eta, a, s.u) : 0.0;
    const Vec3 fp = rotate_into_plane(ft, n);
    const auto res =
        tangential_step(fp, dt * Vec3{vx, vy, 0.0}, kt, nut, dt, fric && incontact, mu * fcon);
    ft = res.f;
    const Vec3 fc = (fric && incontact) ? res.fc : Vec3{0.0, 0.0, 0.0};
    std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %d\n", s.u, s.q, flub, fcon,
                fc.x, fc.y, ft.x - fc.x, ft.y - fc.y, st.nsub, st.fallback);
    first = false;
  }
  return 0;
}
