# Rows of the paper's appendix A_p (eqs. 34-36, "A_p = [xi, Gamma]") that can be read despite the
# garbled print: xi holds the first 21 columns of A_p (u ... zeta_c_dot), nondimensional
# (psi = Omega t, velocities in Omega R).  Each printed line is assigned to a state row by its
# multiblade structure, not by its position:
#   - the Coriolis 2s of eq. 9 (beta_c_dot row: -2 on beta_s_dot; beta_s_dot row: +2 on beta_c_dot;
#     zeta_s_dot row: ~2 on zeta_c_dot);
#   - the gravity term -g/(Omega^2 R) = -1.79e-3 on theta_A (u rows) and U_0 = 0.102 on q (the
#     40 kt w row; 0.00108 in the hover w row);
#   - the centrifugal 1 on the cyclic diagonal (-6.79 = -7.79 + 1).
# The rotor rows follow the w row with U_0 = 0.102, so they are the 40 kt matrix.  Listed: in the
# rotor rows the structurally unambiguous entries with |a| >= 0.05, in the airframe rows (u, w, q)
# their largest entries.  "line": line of the paper's text
# (shared/paper/constrained_predictive_control_of_helicopters.md) the row was read from.
level_40kt:
  beta_0_dot:  {line: 345, beta_0: -7.79, beta_0_dot: -0.931, w: 1.56}
  beta_c_dot:  {line: 346, beta_c: -6.79, beta_c_dot: -0.93, beta_s: -0.948, p: 2.06, q: 0.442, v: 0.451, beta_0: -0.173}
  beta_s_dot:  {line: 348, beta_s: -6.81, beta_s_dot: -0.93, beta_c: 0.91, q: -2.05, p: 0.458, w: 0.717, u: 0.383}
  beta2_c_dot: {line: 358, beta_c: 17.1, beta_c_dot: 0.632, beta_s: 0.661, p: 2.33, q: 1.71, v: 0.448}
  beta2_s_dot: {line: 360, beta_s: 17.1, beta_s_dot: 0.633, beta_c: -0.605, q: -2.33, p: 1.71, u: 0.484}
  beta3_0_dot: {line: 364, beta_0: -14.1, beta_0_dot: -1.65, w: 1.55}
  beta3_c_dot: {line: 366, beta_c: -14.2, beta_c_dot: -1.65, beta_s: -1.66, p: 1.8, q: 2.65}
  beta3_s_dot: {line: 368, beta_s: -14.1, beta_s_dot: -1.65, beta_c: 1.64, p: 2.67, q: -1.82}
  zeta_s_dot:  {line: 353, zeta_c_dot: 2.04, zeta_c: 0.0631, beta_c: 0.0852}
  w:           {line: 343, q: 0.102, beta_0: -0.00437, zeta_0_dot: 0.00331}
  q:           {line: 344, beta_c: -0.00502, q: -0.00793, w: -0.016, zeta_c_dot: -0.0642}
hover_1kt:
  u:           {line: 334, theta: -0.00179, p: -0.00185, zeta_c_dot: 0.0229}
  w:           {line: 335, beta_0: -0.0044, zeta_0_dot: 0.00344, q: 0.00108}
