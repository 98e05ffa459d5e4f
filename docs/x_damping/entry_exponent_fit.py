# docs/x_damping.md section 6.5: the exponent beta of F_N = A s^beta + B s + C s^2 near the entry
# (s = c - x < 0.6 mm) for three lower ends of the window. Usage: entry_exponent_fit.py RUN_DIR...
import sys, math, json, os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fit import best_exponent, power_law, window
for d in sys.argv[1:]:
    c=json.load(open(f'{d}/summary.json'))['normal_contact']['c_m']
    row=[]
    for smin in (1e-6,1e-5,3e-5):
        s,Fn=window(f'{d}/normal_force.csv',c,smin)
        best=best_exponent(power_law(s),Fn,step=0.0005,count=800)
        row.append(f's>{smin:.0e}: {best[1]:.4f} (n={len(s)}, rms {best[0]:.1f}, A {best[2][0]:.0f})')
    print(d,' | '.join(row))
