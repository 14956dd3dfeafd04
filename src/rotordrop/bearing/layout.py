"""Layout of one bearing row's parameter block in the flat float64 kernel arrays.

Compiled kernels receive ``(p, off)``: the parameter vector and the offset of a row block in it,
so one vector can hold several bearings (the upper and lower auxiliary bearings of the free
rotor). This table is the only place that defines the block.
"""

from __future__ import annotations

ROW_FIELDS: tuple[tuple[str, str, str], ...] = (
    # (name, SI unit, meaning)
    ("SG", "m", "distance between the groove curvature centres, S_G = (f_i + f_o - 1) D"),
    ("ALPHA0", "rad", "free (unloaded) contact angle"),
    ("KN", "N m-1.5", "ball load-deflection constant, inner and outer contact in series"),
    ("Z", "1", "number of balls in the row"),
    ("EPS_MODE", "1", "load-distribution factor: 0 classical (Eq. 4.9), 1 end-ball ratio"),
    ("DM", "m", "pitch diameter"),
    ("F0", "1", "Palmgren viscous-torque factor f0"),
    ("NU", "mm2 s-1", "lubricant kinematic viscosity (customary unit, used only in M0)"),
    ("FZ", "1", "Palmgren load-torque factor z in f1 = z (P0/C0)^y"),
    ("FY", "1", "Palmgren load-torque exponent y"),
    ("C0", "N", "static load rating of the row"),
    ("X0", "1", "ISO 76 static radial factor"),
    ("Y0", "1", "ISO 76 static axial factor"),
    ("P1_MODE", "1", "Palmgren P1: 0 angular contact, 1 deep groove (SKF form)"),
    ("Q_LIMIT", "N", "ball load at the validity pressure (4.2 GPa by default)"),
    ("SG_LIMIT", "m", "deflection at which the model leaves its range (S_G)"),
    ("KIND", "1", "the bearing's kind: 0 ball row, 1 cylindrical roller bearing, 2 bushing"),
    ("PD", "m", "a roller bearing's diametral clearance P_d (0 for a ball row: in S_G, α_c)"),
    ("BL", "m", "a bushing's contact length L (0 for a rolling bearing)"),
    ("BH1", "Pa-1", "a bushing's sleeve compliance (1 - ν²)/E"),
    ("BH2", "Pa-1", "a bushing's bore compliance (1 - ν²)/E"),
    ("BPLIM", "Pa", "a bushing's validity pressure (Hertz p0 that ends its range)"),
    ("AR0", "m", "radial distance of the unloaded row's groove curvature centres, S_G cos α_c"),
    ("AA0", "m", "axial distance of the unloaded row's groove curvature centres, S_G sin α_c"),
)

ROW_SIZE = len(ROW_FIELDS)

# Numba folds module-level integers into the kernels; a unit test checks them against ROW_FIELDS.
R_SG, R_ALPHA0, R_KN, R_Z, R_EPS_MODE, R_DM, R_F0, R_NU = 0, 1, 2, 3, 4, 5, 6, 7
R_FZ, R_FY, R_C0, R_X0, R_Y0, R_P1_MODE, R_Q_LIMIT, R_SG_LIMIT = 8, 9, 10, 11, 12, 13, 14, 15
R_KIND, R_PD, R_BL, R_BH1, R_BH2, R_BPLIM, R_AR0, R_AA0 = 16, 17, 18, 19, 20, 21, 22, 23
