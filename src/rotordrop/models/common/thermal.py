"""A station's lumped thermal network and its thermal growth (model.md §12), computed once for
every model: the model hands over the heat its friction and contact damping made at the
station, and reads back the clearance and the bearing's thermal approach.

Five nodes (``layout.THERMAL_NODES``): the rotor's sleeve, the inner ring, the balls, the
outer ring and the housing, each a lumped heat capacity (Incropera & DeWitt 2007, §5.1-5.2);
a chain of conductances inner ring - balls - outer ring - housing - frame, and sleeve - rotor
body (the rub itself conducts nothing: its heat is split between the two at the source,
Blok 1937). The network is linear, so its energy balance holds to round-off and its
steady state and time constants have closed forms (``rotordrop.thermal``).

Thermal growth (free linear expansion, each radius r growing by α ΔT r): the clearance opens
by the inner ring's bore growth and closes by the sleeve's (Eq. 12.4); the balls and races
approach along the contact line when the inner ring runs hotter than the outer ring or the
balls grow (Eq. 12.5: the groove curvature centres of model.md §4 moved with their rings, which
the pair's load model then takes exactly).
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from .layout import (
    TH_QGEN,
    TH_QOUT,
    TP_A_BALL,
    TP_A_RING,
    TP_A_SLEEVE,
    TP_C_B,
    TP_C_H,
    TP_C_I,
    TP_C_O,
    TP_C_S,
    TP_COS_A0,
    TP_D_BALL,
    TP_F_ROLL_B,
    TP_F_ROLL_I,
    TP_F_SLIDE,
    TP_G_BO,
    TP_G_HA,
    TP_G_IB,
    TP_G_OH,
    TP_G_SA,
    TP_GROOVE_I,
    TP_GROOVE_O,
    TP_GROWTH,
    TP_ON,
    TP_PAIR,
    TP_R_BORE,
    TP_R_SLEEVE,
    TP_RHO_I,
    TP_RHO_O,
    TP_SG_SIN_HALF,
    TP_SIN_A0,
    TP_T_AMB,
)


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def thermal_growth(y: np.ndarray, ty: int, p: np.ndarray, tp: int
                   ) -> tuple[float, float, float, float, float]:
    """(Δc, ΔA_r, ΔA_a, ΔS_G, δ_th) of a station whose network's states start at ``y[ty]``
    and parameters at ``p[tp]``: the clearance's thermal change (opening +), the growth of
    the bearing rows' groove geometry (model.md §4: the curvature centres' radial and axial
    distance, and their free distance S_G = (f_i + f_o − 1) D) and the thermal approach of
    balls and races along the contact line, to first order (a preload +). All 0 without a
    network or with its growth switched off; the rows' growth 0 but for a pair.

    Δc = α_r ΔT_i R_bore − α_s ΔT_s R_s (Eq. 12.4);
    ΔA_r = α_r (ΔT_i ρ_i − ΔT_o ρ_o), ΔA_a = α_r (ΔT_i + ΔT_o)/2 · S_G sin α₀,
    ΔS_G = α_r (ΔT_i f_i D + ΔT_o f_o D) − α_b ΔT_b D (Eq. 12.5a), with ρ_i, ρ_o the radii of the
    groove curvature centres, which move with their rings;
    δ_th = ΔA_r cos α₀ + ΔA_a sin α₀ − ΔS_G (Eq. 12.5). A uniform temperature leaves δ_th = 0
    and the rows' loads as they were (the bearing only scales)."""
    if p[tp + TP_ON] != 1.0 or p[tp + TP_GROWTH] != 1.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    ta = p[tp + TP_T_AMB]
    dts = y[ty] - ta
    dti = y[ty + 1] - ta
    dtb = y[ty + 2] - ta
    dto = y[ty + 3] - ta
    a_r = p[tp + TP_A_RING]
    dc = a_r * dti * p[tp + TP_R_BORE] - p[tp + TP_A_SLEEVE] * dts * p[tp + TP_R_SLEEVE]
    dAr = a_r * (dti * p[tp + TP_RHO_I] - dto * p[tp + TP_RHO_O])
    dAa = a_r * (dti + dto) * p[tp + TP_SG_SIN_HALF]
    dSG = (a_r * (dti * p[tp + TP_GROOVE_I] + dto * p[tp + TP_GROOVE_O])
           - p[tp + TP_A_BALL] * dtb * p[tp + TP_D_BALL])
    approach = dAr * p[tp + TP_COS_A0] + dAa * p[tp + TP_SIN_A0] - dSG
    if p[tp + TP_PAIR] != 1.0:
        return dc, 0.0, 0.0, 0.0, approach
    return dc, dAr, dAa, dSG, approach


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def thermal_rates(y: np.ndarray, ty: int, p: np.ndarray, tp: int, sliding_power: float,
                  rolling_power: float, dy: np.ndarray) -> None:
    """The network's state derivatives into ``dy[ty:]`` (nothing without a network).

    ``sliding_power``: the heat of the rotor-ring rub (cylinder, axial and end-face friction),
    split between the sleeve (share F_SLIDE) and the inner ring; ``rolling_power``: the heat
    inside the bearing (ring torque, contact damping), split between the balls, the inner ring
    and the outer ring. C_j dT_j/dt = q_j − Σ G_jk (T_j − T_k) (Eq. 12.1); the heat taken in
    and the heat given to the ambient ride along, so that their balance with the stored heat
    Σ C_j (T_j − T_amb) is checked after the run (Eq. 12.2)."""
    if p[tp + TP_ON] != 1.0:
        return
    ta = p[tp + TP_T_AMB]
    ts = y[ty]
    ti = y[ty + 1]
    tb = y[ty + 2]
    to = y[ty + 3]
    th = y[ty + 4]
    q_ib = p[tp + TP_G_IB] * (ti - tb)
    q_bo = p[tp + TP_G_BO] * (tb - to)
    q_oh = p[tp + TP_G_OH] * (to - th)
    q_ha = p[tp + TP_G_HA] * (th - ta)
    q_sa = p[tp + TP_G_SA] * (ts - ta)
    f_s = p[tp + TP_F_SLIDE]
    f_b = p[tp + TP_F_ROLL_B]
    f_i = p[tp + TP_F_ROLL_I]
    dy[ty] = (f_s * sliding_power - q_sa) / p[tp + TP_C_S]
    dy[ty + 1] = ((1.0 - f_s) * sliding_power + f_i * rolling_power - q_ib) / p[tp + TP_C_I]
    dy[ty + 2] = (f_b * rolling_power + q_ib - q_bo) / p[tp + TP_C_B]
    dy[ty + 3] = ((1.0 - f_b - f_i) * rolling_power + q_bo - q_oh) / p[tp + TP_C_O]
    dy[ty + 4] = (q_oh - q_ha) / p[tp + TP_C_H]
    dy[ty + TH_QGEN] = sliding_power + rolling_power
    dy[ty + TH_QOUT] = q_sa + q_ha
