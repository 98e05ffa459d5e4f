# docs/x_damping.md section 6.6: each member of the p-degree family 32 x 8, 64 x 16, 128 x 32 graded
# (x_focus_power POWER) towards its own zone ends, taken from the uniform run of the same member (pass 0)
# and then from the graded run (pass 1 ...). Usage: entry_fitted_family.py DEGREE POWER OUT.jsonl PASSES
# (PROBE: the x_grading_probe executable, SCENE: the scene; defaults: the build tree and the reference scene)
import json, subprocess, sys, os
exe=os.environ.get("PROBE","build/bin/x_grading_probe"); scene=os.environ.get("SCENE","comparisons/scenes/reference.json")
p=sys.argv[1]; power=sys.argv[2]; out=sys.argv[3]; passes=int(sys.argv[4]) if len(sys.argv)>4 else 1
def run(args):
    r=subprocess.run([exe,scene]+args,capture_output=True,text=True)
    return json.loads(r.stdout.strip().splitlines()[-1])
for n in (32,64,128):
    base=[f"models.fem.degree={p}",f"models.fem.cells_per_wavelength={n}",f"models.fem.stator_cells_through_height={n//4}"]
    u=run(base)
    c,b=u["c_m"],u["b_m"]
    for k in range(passes):
        g=run(base+[f"models.fem.x_focus_m=[{c!r},{-b!r}]",f"models.fem.x_focus_power={power}","--probe","-0.3011066301769623","--no-load"])
        g["pass"]=k; g["focus"]=[c,-b]; g["uniform_c"]=u["c_m"]; g["power"]=power
        with open(out,"a") as f: f.write(json.dumps(g)+"\n")
        print(n,k,json.dumps(g),flush=True)
        c,b=g["c_m"],g["b_m"]
