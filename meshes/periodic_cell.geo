// One wavelength of the planar stator-rotor model (formulation.md §5, §6): stator strip, optional
// contact layer, optional rotor strip, stacked in z, x in [-L/2, L/2]. Structured quadrilaterals
// (transfinite), so the left and right edges match node by node for periodicity.
//
// The stator top and the layer (or rotor) bottom are distinct curves on the same line: their nodes
// coincide but are not shared, so the model decides per node whether the bodies are bonded.
// Parameters (gmsh -setnumber NAME VALUE):
//   L hs hc hr    wavelength, stator/layer/rotor heights [m]
//   nx            cells per wavelength (all bodies: the interface nodes coincide)
//   ns nc nr      cells through the stator/layer/rotor height
//   gs            stator progression, bottom to top: each cell gs times the one below (< 1: cells
//                 shrink toward the contact; the model sets it from the whole height's top/bottom ratio)
//   layer rotor   0/1: mesh the layer / the rotor
// Physical tags: surfaces 1 stator, 2 layer, 3 rotor; curves 1 left, 2 right, 10 stator bottom,
// 11 stator top, 20 layer bottom, 21 layer top (only without rotor), 30 rotor bottom (only without layer), 31 rotor top.
DefineConstant[ L = 0.0234, hs = 0.00654, hc = 0.0002, hr = 0.0035, nx = 32, ns = 4, nc = 1,
                nr = 2, gs = 1, layer = 0, rotor = 0 ];
Geometry.AutoCoherence = 0;
Mesh.MshFileVersion = 2.2;
Mesh.ElementOrder = 1;

z0 = -hs/2; z1 = hs/2; z2 = z1 + hc; z3 = z2 + hr;
left[] = {}; right[] = {};

// stator: points 1-4, curves 1-4 (vertical curves run upward on both sides)
Point(1) = {-L/2, z0, 0}; Point(2) = {L/2, z0, 0}; Point(3) = {L/2, z1, 0}; Point(4) = {-L/2, z1, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {4, 3}; Line(4) = {1, 4};
Curve Loop(1) = {1, 2, -3, -4}; Plane Surface(1) = {1};
Transfinite Curve{1, 3} = nx + 1; Transfinite Curve{2, 4} = ns + 1 Using Progression gs;
Transfinite Surface{1}; Recombine Surface{1};
Physical Surface(1) = {1};
left[] += {4}; right[] += {2};
Physical Curve(10) = {1}; Physical Curve(11) = {3};

If (layer)
  Point(5) = {-L/2, z1, 0}; Point(6) = {L/2, z1, 0}; Point(7) = {L/2, z2, 0}; Point(8) = {-L/2, z2, 0};
  Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {8, 7}; Line(8) = {5, 8};
  Curve Loop(2) = {5, 6, -7, -8}; Plane Surface(2) = {2};
  Transfinite Curve{5, 7} = nx + 1; Transfinite Curve{6, 8} = nc + 1;
  Transfinite Surface{2}; Recombine Surface{2};
  Physical Surface(2) = {2};
  left[] += {8}; right[] += {6};
  Physical Curve(20) = {5};
  If (!rotor)
    Physical Curve(21) = {7}; // free top: clamped for a rigid rotor
  EndIf
EndIf

If (rotor)
  If (layer)
    // bonded to the layer: shares its top curve and nodes
    Point(11) = {L/2, z3, 0}; Point(12) = {-L/2, z3, 0};
    Line(10) = {7, 11}; Line(11) = {12, 11}; Line(12) = {8, 12};
    Curve Loop(3) = {7, 10, -11, -12}; Plane Surface(3) = {3};
  Else
    // separated from the stator by the (point) layer height
    Point(9) = {-L/2, z2, 0}; Point(10) = {L/2, z2, 0};
    Point(11) = {L/2, z3, 0}; Point(12) = {-L/2, z3, 0};
    Line(9) = {9, 10}; Line(10) = {10, 11}; Line(11) = {12, 11}; Line(12) = {9, 12};
    Curve Loop(3) = {9, 10, -11, -12}; Plane Surface(3) = {3};
    Transfinite Curve{9} = nx + 1;
    Physical Curve(30) = {9};
  EndIf
  Transfinite Curve{11} = nx + 1; Transfinite Curve{10, 12} = nr + 1;
  Transfinite Surface{3}; Recombine Surface{3};
  Physical Surface(3) = {3};
  left[] += {12}; right[] += {10};
  Physical Curve(31) = {11};
EndIf

Physical Curve(1) = left[];
Physical Curve(2) = right[];
