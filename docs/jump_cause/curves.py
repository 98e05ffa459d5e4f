# docs/jump_cause.md: FE sweep-up trace (trace 2 of resonance_traces.csv) against the reduced one
# (trace 3 of a dense reduced resonance.csv) at fixed first-harmonic amplitude. Paths as in the note.
import csv, sys, bisect
def branch(path, trace):
    rows=[r for r in csv.DictReader(open(path)) if r['trace']==trace]
    A=[];f=[];al=[]
    for r in rows:
        a=float(r['stator_amplitude_m'])
        if A and a<=A[-1]: continue
        A.append(a); f.append(float(r['frequency_hz'])); al.append(float(r['alpha']))
    return A,f,al
def interp(x,X,Y):
    i=bisect.bisect_left(X,x); i=min(max(i,1),len(X)-1)
    t=(x-X[i-1])/(X[i]-X[i-1]); return Y[i-1]+t*(Y[i]-Y[i-1])
def fold(A,f,al):
    i=max(range(len(f)),key=lambda j:f[j]); return A[i],f[i],al[i]
Ar,fr,ar=branch('/tmp/jc_red/resonance.csv','3')
print("reduced fold at A=%.4g um f=%.3f alpha=%.4f"%tuple([fold(Ar,fr,ar)[0]*1e6]+list(fold(Ar,fr,ar)[1:])))
for p in sys.argv[1:]:
    A,f,al=branch(p+'/resonance_traces.csv','2')
    a0,f0,l0=fold(A,f,al); print(p, "FE fold at A=%.4g um f=%.3f alpha=%.4f"%(a0*1e6,f0,l0))
    for a in [0.15e-6,0.2e-6,0.3e-6,0.4e-6,0.45e-6,0.5e-6,0.7e-6,1e-6,1.5e-6,2e-6]:
        if a<max(A[0],Ar[0]) or a>min(A[-1],Ar[-1]): continue
        print("   A=%.2f um  f_FE-f_red = %8.3f Hz  alpha FE %.4f red %.4f"%(a*1e6,interp(a,A,f)-interp(a,Ar,fr),interp(a,A,al),interp(a,Ar,ar)))
