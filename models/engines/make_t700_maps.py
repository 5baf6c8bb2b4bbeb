"""Write the generic T700-class map tables (t700_compressor.csv, t700_power_turbine.csv).

The T700 maps (Ballin 1988, NASA TM-100991) are not public. These are public
generic NPSS maps as published in pyCycle (OpenMDAO/pyCycle, Apache-2.0,
pycycle/maps/axi5.py and pycycle/maps/lpt2269.py), re-expressed in
rotordrive's map layout (docs/engine.md). rotordrive scales them to the
T700 design point when it reads the engine file; the numbers here are the
unscaled map values. Run: python3 make_t700_maps.py
"""
import math

# AXI5 (NPSS axi-5.map, axial compressor), alpha = 0 slice.
NC = [0.400, 0.500, 0.600, 0.700, 0.800, 0.900, 0.950, 1.000, 1.050, 1.100]
RLINE = [1.000, 1.200, 1.400, 1.600, 1.800, 2.000, 2.200, 2.400, 2.600]
WC = [
    [4.8430, 5.1909, 5.5289, 5.8564, 6.1729, 6.4780, 6.7714, 7.0525, 7.3212],
    [6.8115, 7.1360, 7.4477, 7.7462, 8.03130, 8.30260, 8.56000, 8.80330, 9.03230],
    [8.9765, 9.2855, 9.5780, 9.8535, 10.1121, 10.3536, 10.5781, 10.7855, 10.9760],
    [11.0367, 11.4245, 11.7795, 12.1017, 12.3913, 12.6485, 12.8738, 13.0679, 13.2314],
    [14.5914, 15.1491, 15.6401, 16.0650, 16.4249, 16.7213, 16.9563, 17.1322, 17.2515],
    [20.0347, 21.0987, 21.9935, 22.7217, 23.2879, 23.6987, 23.9625, 24.0887, 24.1034],
    [23.2785, 24.4288, 25.3829, 26.1447, 26.7207, 27.1196, 27.3519, 27.4292, 27.4293],
    [28.6553, 29.0317, 29.3528, 29.6202, 29.8354, 30.0000, 30.1159, 30.1849, 30.2090],
    [30.5418, 30.7022, 30.8417, 30.9606, 31.0595, 31.1387, 31.1988, 31.2402, 31.2635],
    [31.4065, 31.4886, 31.5601, 31.6213, 31.6723, 31.7133, 31.7445, 31.7661, 31.7782],
]
EFF = [
    [0.6673, 0.6982, 0.7210, 0.7340, 0.7349, 0.7208, 0.6849, 0.6177, 0.5090],
    [0.7098, 0.7315, 0.7471, 0.7553, 0.7550, 0.7445, 0.7199, 0.6759, 0.6082],
    [0.7399, 0.7577, 0.7704, 0.7771, 0.7770, 0.7690, 0.7502, 0.7172, 0.6673],
    [0.7425, 0.7677, 0.7867, 0.7985, 0.8019, 0.7954, 0.7752, 0.7366, 0.6757],
    [0.7489, 0.7833, 0.8103, 0.8287, 0.8372, 0.8338, 0.8141, 0.7722, 0.7033],
    [0.7138, 0.7681, 0.8120, 0.8440, 0.8617, 0.8624, 0.8390, 0.7825, 0.6847],
    [0.7111, 0.7667, 0.8116, 0.8443, 0.8626, 0.8638, 0.8408, 0.7849, 0.6883],
    [0.8151, 0.8306, 0.8424, 0.8500, 0.8530, 0.8510, 0.8427, 0.8264, 0.8013],
    [0.8267, 0.8319, 0.8353, 0.8370, 0.8368, 0.8346, 0.8299, 0.8222, 0.8113],
    [0.8180, 0.8199, 0.8209, 0.8208, 0.8197, 0.8176, 0.8141, 0.8091, 0.8024],
]
PR = [
    [1.2763, 1.2720, 1.2629, 1.2490, 1.2306, 1.2076, 1.1796, 1.1460, 1.1072],
    [1.4620, 1.4520, 1.4364, 1.4152, 1.3888, 1.3573, 1.3201, 1.2766, 1.2274],
    [1.7279, 1.7111, 1.6871, 1.6561, 1.6185, 1.5747, 1.5237, 1.4651, 1.3995],
    [2.1250, 2.1062, 2.0723, 2.0239, 1.9616, 1.8865, 1.7973, 1.6934, 1.5771],
    [2.8737, 2.8679, 2.8280, 2.7549, 2.6505, 2.5175, 2.3541, 2.1604, 1.9432],
    [4.1211, 4.2350, 4.2502, 4.1658, 3.9861, 3.7202, 3.3667, 2.9333, 2.4492],
    [4.8577, 5.0260, 5.0648, 4.9720, 4.7525, 4.4188, 3.9702, 3.4187, 2.8058],
    [5.9603, 5.8925, 5.7804, 5.6258, 5.4313, 5.2000, 4.9289, 4.6166, 4.2701],
    [6.2935, 6.1874, 6.0632, 5.9218, 5.7642, 5.5914, 5.4014, 5.1930, 4.9678],
    [6.4390, 6.3324, 6.2162, 6.0908, 5.9568, 5.8145, 5.6627, 5.5004, 5.3284],
]
# Keep R >= 1.4: below it the 0.90/0.95 speed lines fold over (pressure ratio
# falls towards stall), so pressure ratio would not fix the operating point.
R_MIN, R_MAX = 1.4, 2.6

with open("t700_compressor.csv", "w") as f:
    f.write("# Generic axial compressor map AXI5 (NPSS axi-5.map as published in pyCycle,\n")
    f.write("# OpenMDAO/pyCycle pycycle/maps/axi5.py, alpha = 0), unscaled. NOT T700 data:\n")
    f.write("# the T700 map (Ballin 1988) is not public. beta = (2.6 - Rline) / 1.2, so\n")
    f.write("# beta = 0 is the choke line (Rline 2.6) and beta = 1 the surge line (Rline 1.4;\n")
    f.write("# the map's stall line Rline 1.0 is cut because the 0.90/0.95 lines fold over there).\n")
    f.write("# Map design point (pyCycle defaults): speed 1.0, Rline 2.0 = beta 0.5.\n")
    f.write("# Written by make_t700_maps.py.\n")
    f.write("speed,beta,flow,pressure_ratio,efficiency\n")
    for i, nc in enumerate(NC):
        for j in range(len(RLINE) - 1, -1, -1):
            r = RLINE[j]
            if r < R_MIN - 1e-9:
                continue
            beta = (R_MAX - r) / (R_MAX - R_MIN)
            f.write(f"{nc:.3f},{beta:.6f},{WC[i][j]:.4f},{PR[i][j]:.4f},{EFF[i][j]:.4f}\n")

# LPT2269 (NPSS lpt2269.map), alpha = 1 slice: choked over its whole PR range 3..8.
NP = [0.60, 0.70, 0.80, 0.90, 1.00, 1.10, 1.20]
PRT = [3.00, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75, 5.0, 5.25, 5.5, 5.75, 6.0, 6.25, 6.5, 6.75, 7.0, 7.25, 7.5, 8.0]
EFFT = [
    [0.8388, 0.8309, 0.8234, 0.8159, 0.8091, 0.8030, 0.7975, 0.7924, 0.7876, 0.7832, 0.7791, 0.7753, 0.7717, 0.7684, 0.7652, 0.7623, 0.7595, 0.7568, 0.7542, 0.7495],
    [0.8878, 0.8813, 0.8745, 0.8685, 0.8629, 0.8577, 0.8528, 0.8484, 0.8443, 0.8404, 0.8368, 0.8334, 0.8302, 0.8272, 0.8242, 0.8210, 0.8179, 0.8150, 0.8122, 0.8071],
    [0.9201, 0.9152, 0.9105, 0.9061, 0.9018, 0.8978, 0.8940, 0.8905, 0.8872, 0.8840, 0.8810, 0.8776, 0.8741, 0.8707, 0.8676, 0.8646, 0.8618, 0.8590, 0.8565, 0.8516],
    [0.9381, 0.9360, 0.9336, 0.9310, 0.9283, 0.9257, 0.9231, 0.9206, 0.9182, 0.9153, 0.9119, 0.9087, 0.9056, 0.9027, 0.8999, 0.8973, 0.8948, 0.8924, 0.8901, 0.8858],
    [0.9447, 0.9455, 0.9456, 0.9450, 0.9440, 0.9429, 0.9417, 0.9404, 0.9383, 0.9355, 0.9327, 0.9301, 0.9276, 0.9252, 0.9229, 0.9207, 0.9186, 0.9165, 0.9146, 0.9099],
    [0.9415, 0.9454, 0.9479, 0.9495, 0.9504, 0.9510, 0.9512, 0.9511, 0.9492, 0.9472, 0.9452, 0.9433, 0.9414, 0.9396, 0.9378, 0.9361, 0.9344, 0.9326, 0.9304, 0.9262],
    [0.9295, 0.9366, 0.9419, 0.9458, 0.9487, 0.9509, 0.9526, 0.9538, 0.9528, 0.9517, 0.9505, 0.9493, 0.9481, 0.9468, 0.9456, 0.9444, 0.9432, 0.9413, 0.9395, 0.9360],
]
WP = [153.812, 153.511, 153.061, 151.859, 149.899, 146.344, 141.569]  # choked value of each speed line
WP_DESIGN = 149.899
PR_LOW = [1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75]

def ellipse(pr):
    # Stodola's ellipse law, normalised to 1 at the map's lowest (choked) PR 3.0.
    return math.sqrt(1.0 - pr ** -2) / math.sqrt(1.0 - 3.0 ** -2)

with open("t700_power_turbine.csv", "w") as f:
    f.write("# Generic power-turbine map: LPT2269 (NPSS lpt2269.map as published in pyCycle,\n")
    f.write("# OpenMDAO/pyCycle pycycle/maps/lpt2269.py, alpha = 1), unscaled. NOT T700 data.\n")
    f.write("# flow = corrected flow / its value at speed 1.0 (149.899 lbm/s, choked).\n")
    f.write("# The published map covers pressure ratio 3..8 only (choked: flow constant);\n")
    f.write("# below 3 (part power of a free power turbine) flow follows Stodola's ellipse\n")
    f.write("# law sqrt(1 - PR^-2), matched at PR 3, and efficiency is held at its PR-3\n")
    f.write("# value (assumption). Map design point (pyCycle defaults): speed 1.0, PR 6.0.\n")
    f.write("# Written by make_t700_maps.py.\n")
    f.write("speed,pressure_ratio,flow,efficiency\n")
    for i, n in enumerate(NP):
        for pr in PR_LOW:
            f.write(f"{n:.2f},{pr:.2f},{WP[i] / WP_DESIGN * ellipse(pr):.6f},{EFFT[i][0]:.4f}\n")
        for j, pr in enumerate(PRT):
            f.write(f"{n:.2f},{pr:.2f},{WP[i] / WP_DESIGN:.6f},{EFFT[i][j]:.4f}\n")
