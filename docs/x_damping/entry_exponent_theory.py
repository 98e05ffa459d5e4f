# docs/x_damping.md section 6.5: the entry exponent a half-plane predicts, tan(pi beta) = D 2 d_z v_w / (E b_s),
# static (D = 1) and for the load moving over the stator at v_w (steady subsonic, plane stress):
# D = K(v_w) / K(0), K(v) = (v/c_2)^2 alpha_1 / (G R(v)), R = 4 alpha_1 alpha_2 - (1 + alpha_2^2)^2,
# alpha_i = sqrt(1 - v^2/c_i^2); c_1 the plate's P-wave speed, c_2 the shear-wave speed. Reference scene.
import math
E=0.3*110e9; nu=0.34; b=0.02; vw=0.0234*42200
kz=1e9*0.0056/0.0002; dz=0.1*kz/(2*math.pi*42200)
def D(rho):
    G=E/(2*(1+nu)); c2=math.sqrt(G/rho); c1=math.sqrt(E/(rho*(1-nu*nu)))
    a1=math.sqrt(1-(vw/c1)**2); a2=math.sqrt(1-(vw/c2)**2)
    R=4*a1*a2-(1+a2*a2)**2
    K=(vw/c2)**2*a1/(G*R)
    return K/(2/E), vw/c2
for rho in (88,4400,8800,9240):
    d,m=D(rho)
    for F in (0.5,1,2,4):
        t=2*F*dz*vw/(E*b)
        print(f"rho {rho} v/c2 {m:.3f} D {d:.3f} F {F} beta static {math.atan(t)/math.pi:.4f} moving {math.atan(d*t)/math.pi:.4f}")
