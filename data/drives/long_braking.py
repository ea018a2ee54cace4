"""Writes long-braking.csv: 100 km/h to rest at 3.5 m/s^2 (0.36 g), a
straight, level road, the head's specific force and rates (rates zero).

1 s at speed, a linear 0.5 s onset, 3.5 m/s^2 held, a linear 0.5 s release
that ends at standstill (the speed lost is 3.5 * (hold + 0.5) = 100 km/h),
3 s at rest; 100 Hz rows. Run: python3 data/drives/long_braking.py
"""

V0, DECEL, RAMP, START, DT = 100 / 3.6, 3.5, 0.5, 1.0, 0.01
HOLD = V0 / DECEL - RAMP
STOP = START + 2 * RAMP + HOLD


def deceleration(t):
    if t < START or t >= STOP:
        return 0.0
    if t < START + RAMP:
        return DECEL * (t - START) / RAMP
    if t < START + RAMP + HOLD:
        return DECEL
    return DECEL * (STOP - t) / RAMP


rows = ["t,f_x,f_y,f_z,omega_x,omega_y,omega_z"]
for k in range(round((STOP + 3.0) / DT) + 1):
    d = deceleration(k * DT)
    rows.append(f"{k * DT:.2f},{-d if d else 0.0:.6f},0,9.81,0,0,0")
with open(__file__.replace("long_braking.py", "long-braking.csv"), "w") as f:
    f.write("\n".join(rows) + "\n")
