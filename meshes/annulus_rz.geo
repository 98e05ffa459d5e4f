// r-z section of the stator annulus for the axisymmetric harmonic model (formulation.md §6):
// r in [ri, ra], z in [0, h]. The contact strip [ra - s, ra] is a block of its own so that its
// top edge carries nodes for the radial mode profile; the inner block is graded toward it.
// With a tooth ring (ht > 0) the section is L-shaped: a base plate of height h - ht over
// [ri, ra] and the ring of teeth [ra - s, ra] x [h - ht, h] on it.
// Parameters (gmsh -setnumber NAME VALUE):
//   ri ra h s     radii, total height, contact strip (= tooth ring) width [m]
//   n1 n2 nz      cells across [ri, ra - s], across the strip, through the (base) height
//   g             progression of the inner block from ri outward: each cell g times the one inside
//                 (< 1: cells shrink outward; the model sets it from the block's outer/inner cell ratio)
//   ht nt         tooth height [m] (0: solid section) and cells through it
// Physical tags: surfaces 1 solid stator, 2 tooth ring; curves 1 inner edge (clamped),
// 2 outer edge, 3 bottom, 4 top of the contact strip, 5 free top of the base (teeth only).
DefineConstant[ ri = 0.010, ra = 0.030, h = 0.00654, s = 0.0056, n1 = 12, n2 = 4, nz = 4, g = 1,
                ht = 0, nt = 2 ];
Mesh.MshFileVersion = 2.2;
Mesh.ElementOrder = 1;

rs = ra - s;
hb = h - ht;
Point(1) = {ri, 0, 0}; Point(2) = {rs, 0, 0}; Point(3) = {ra, 0, 0};
Point(4) = {ra, hb, 0}; Point(5) = {rs, hb, 0}; Point(6) = {ri, hb, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {5, 4}; Line(5) = {6, 5};
Line(6) = {1, 6}; Line(7) = {2, 5};
Curve Loop(1) = {1, 7, -5, -6}; Plane Surface(1) = {1};
Curve Loop(2) = {2, 3, -4, -7}; Plane Surface(2) = {2};
Transfinite Curve{1, 5} = n1 + 1 Using Progression g;
Transfinite Curve{2, 4} = n2 + 1;
Transfinite Curve{3, 6, 7} = nz + 1;
Transfinite Surface{1, 2}; Recombine Surface{1, 2};
Physical Surface(1) = {1, 2};
Physical Curve(1) = {6};
Physical Curve(3) = {1, 2};
If (ht > 0)
  Point(7) = {ra, h, 0}; Point(8) = {rs, h, 0};
  Line(8) = {4, 7}; Line(9) = {8, 7}; Line(10) = {5, 8};
  Curve Loop(3) = {4, 8, -9, -10}; Plane Surface(3) = {3};
  Transfinite Curve{9} = n2 + 1; Transfinite Curve{8, 10} = nt + 1;
  Transfinite Surface{3}; Recombine Surface{3};
  Physical Surface(2) = {3};
  Physical Curve(2) = {3, 8};
  Physical Curve(4) = {9};
  Physical Curve(5) = {5};
Else
  Physical Curve(2) = {3};
  Physical Curve(4) = {4, 5};
EndIf
