% Facet's default semantic net of an indoor scene: seed 003 (Nuechter et al., "Automatic model
% refinement for 3D reconstruction with mobile robots") fig. 2, written as Prolog facts.
%
% Syntax (see include/facet/semantic/knowledge.hpp and docs/semantic.md):
%   label(L).            an assignable label
%   wildcard(L).         the label that passes every relation (the paper's nofeature condition
%                        "parallel(X, _) :- X == nofeature.")
%   rel(A, B).           planes labelled A and B may stand in relation rel
%   \+ rel(A, B).        a "not" arc of the net (asserting it as well is a contradiction)
% Each group of relations is closed: for every plane (pair) exactly one relation of the group is
% observed, and the labels must admit it. Symmetric relations are listed both ways; above(A, B)
% comes with under(B, A).

label(wall).
label(floor).
label(ceiling).
label(door).          % a door leaf, open (any angle to its wall) or closed (parallel)
wildcard(nofeature).

% --- orientation of a plane to the up axis: horizontal, vertical or slanted ---------------------
horizontal(floor).
horizontal(ceiling).
vertical(wall).
vertical(door).

% --- size from the points: small (clutter), doorsize (a vertical door-sized plane), large -------
large(wall).
large(floor).
large(ceiling).
doorsize(door).

% --- angle: parallel, orthogonal, oblique --------------------------------------------------------
parallel(floor, floor).
parallel(ceiling, floor).
parallel(ceiling, ceiling).
parallel(floor, ceiling).
parallel(wall, wall).
parallel(wall, door).      % a closed door lies in its wall
parallel(door, wall).
parallel(door, door).

orthogonal(ceiling, door).
orthogonal(ceiling, wall).
orthogonal(floor, door).
orthogonal(floor, wall).
orthogonal(door, ceiling).
orthogonal(wall, ceiling).
orthogonal(door, floor).
orthogonal(wall, floor).
orthogonal(wall, wall).    % walls are "parallel or orthogonal"
orthogonal(wall, door).
orthogonal(door, wall).
orthogonal(door, door).

oblique(door, wall).       % an open door leaf stands at any angle to the walls
oblique(wall, door).
oblique(door, door).
\+ oblique(wall, wall).

% --- heights of the centroids along the up axis: above, under, equalheight ----------------------
above(ceiling, floor).
under(floor, ceiling).
above(wall, floor).
under(floor, wall).
above(door, floor).
under(floor, door).
above(ceiling, wall).
under(wall, ceiling).
above(ceiling, door).
under(door, ceiling).
above(wall, door).         % a door is lower than the walls around it
under(door, wall).
equalheight(door, wall).
equalheight(wall, door).
above(wall, wall).         % walls are cut differently by clutter and windows
under(wall, wall).
equalheight(wall, wall).
equalheight(floor, floor).
equalheight(ceiling, ceiling).
equalheight(door, door).
\+ above(floor, ceiling).
