// r-z section of the stator annulus for the axisymmetric harmonic model (formulation.md §6):
// r in [ri, ra], z in [0, h]. The contact strip [ra - s, ra] is a block of its own so that its
// top edge carries nodes for the radial mode profile; the inner block is graded toward it.
// Parameters (gmsh -setnumber NAME VALUE):
//   ri ra h s     radii, height, contact strip width [m]
//   n1 n2 nz      cells across [ri, ra - s], across the strip, through the height
//   g             grading ratio of the inner block from ri outward (< 1: cells shrink outward)
// Physical tags: surface 1 stator; curves 1 inner edge (clamped), 2 outer edge, 3 bottom, 4 top.
DefineConstant[ ri = 0.010, ra = 0.030, h = 0.00654, s = 0.0056, n1 = 12, n2 = 4, nz = 4, g = 1 ];
Mesh.MshFileVersion = 2.2;
Mesh.ElementOrder = 1;

rs = ra - s;
Point(1) = {ri, 0, 0}; Point(2) = {rs, 0, 0}; Point(3) = {ra, 0, 0};
Point(4) = {ra, h, 0}; Point(5) = {rs, h, 0}; Point(6) = {ri, h, 0};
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
Physical Curve(2) = {3};
Physical Curve(3) = {1, 2};
Physical Curve(4) = {4, 5};
