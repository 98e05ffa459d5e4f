import csv, math, sys
def solve(A,b):
    n=len(b); M=[row[:]+[b[i]] for i,row in enumerate(A)]
    for i in range(n):
        p=max(range(i,n),key=lambda r:abs(M[r][i])); M[i],M[p]=M[p],M[i]
        for r in range(n):
            if r!=i:
                f=M[r][i]/M[i][i]
                for k in range(i,n+1): M[r][k]-=f*M[i][k]
    return [M[i][n]/M[i][i] for i in range(n)]
def lsq(cols,F):
    A=[[sum(a*b for a,b in zip(ci,cj)) for cj in cols] for ci in cols]
    b=[sum(a*f for a,f in zip(ci,F)) for ci in cols]
    x=solve(A,b); r=[sum(x[k]*cols[k][i] for k in range(len(cols)))-F[i] for i in range(len(F))]
    return x, math.sqrt(sum(v*v for v in r)/len(r))
def load(path,c,smax=6e-4):
    rows=[(float(r['x_m']),float(r['normal_force_n_m'])) for r in csv.DictReader(open(path))]
    return sorted(set((c-x,f) for x,f in rows if 0<c-x<smax and f>0))
def best_exponent(columns, F, step=0.0025, count=400):
    """Grid search in the exponent e = step, 2 step, ... (count - 1) step, linear least squares in the
    rest: columns(e) gives the model's columns. Returns (rms, e, coefficients) of the best fit."""
    best=None
    for i in range(1,count):
        e=i*step
        x,rms=lsq(columns(e),F)
        if best is None or rms<best[0]: best=(rms,e,x)
    return best
def power_law(s):
    """A s^beta + B s + C s^2"""
    return lambda b: [[v**b for v in s],s,[v*v for v in s]]
def window(path,c,smin,smax=6e-4):
    """s in units of 0.1 mm and F_N of the samples with smin < s < smax"""
    pts=[p for p in load(path,c,smax) if p[0]>smin]
    return [p[0]/1e-4 for p in pts],[p[1] for p in pts]
if __name__=='__main__':
    path,c=sys.argv[1],float(sys.argv[2])
    for smin in (1e-6,1e-5):
        s,F=window(path,c,smin)
        best=best_exponent(power_law(s),F)
        print('smin %.0e n %d  A s^beta + B s + C s^2: beta=%.4f A=%.1f B=%.1f C=%.1f rms=%.2f'%(smin,len(s),best[1],*best[2],best[0]))
        best=best_exponent(lambda e: [[1.0]*len(s),[v**e for v in s],s],F)
        print('              J + K s^e + B s:   e=%.4f J=%.1f K=%.1f B=%.1f rms=%.2f'%(best[1],*best[2],best[0]))
