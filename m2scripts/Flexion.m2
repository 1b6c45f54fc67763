-- Flexion.m2: the package Flexion, the Macaulay2 side of the flexion pipeline.
--
-- Seed 001 (Nawratil 2024, "Redefinition of higher-order flexibility"): if X does not
-- belong to a continuous flexion, its flexion order is the number of coinciding
-- realizations at X (the multiplicity of X in V(I)) minus 1; otherwise it is infinity.
--
-- The Python pipeline writes a small driver that defines the ring, the ideal I of the
-- constraint system and the maximal ideal mX of X (generated variable names a, z1, z2 ...;
-- over a number field the variable a and its minimal polynomial are part of I and mX),
-- then loads this package (loadPackage with FileName) and calls globalMultiplicity.  No string from a user's file is
-- ever part of a script.  Results are printed as lines "@@key value", with flush, since
-- buffered output is lost when the process is killed at the time limit.

newPackage("Flexion",
    Version => "0.1",
    Date => "December 2026",
    Headline => "flexion order of a configuration: multiplicity of X, U-resultants",
    PackageImports => {"PrimaryDecomposition"},
    PackageExports => {"Resultants"},
    DebuggingMode => false)

export {"isolatedBySaturation", "globalMultiplicity", "printTagged", "lowestPower", "uResultant",
    "rprLevelIdeal", "sturmCount", "finitePoints", "rprFinitePoints"}

-- isolatedBySaturation(I, mX)
--   USAGE:   isolatedBySaturation(I, mX); I an ideal, mX the maximal ideal of the point X
--   RETURN:  (iso, J): J = I : mX^infinity, iso = true if X is an isolated point of V(I)
--            (J does not vanish at X), false if a component of dimension >= 1 passes
--            through X
--   NOTE:    J keeps every primary component of I but the mX-primary one.
--   EXAMPLE: R = QQ[x,y]; isolatedBySaturation(ideal(x*y, y^2), ideal(x,y))  -- (false, ...)
isolatedBySaturation = (I, mX) -> (
    J := saturate(I, mX);
    (not isSubset(J, mX), J)
    )

-- globalMultiplicity(I, mX)
--   USAGE:   globalMultiplicity(I, mX); I an ideal in a polynomial ring over QQ, mX the
--            maximal ideal of the point X
--   RETURN:  a HashTable with keys
--              "gdim"     the dimension of I
--              "isolated" true if X is an isolated point of V(I)
--              "mult"     the multiplicity of X: the sum over the 0-dimensional primary
--                         components Q through X of degree Q / degree mX; -1 if not isolated
--              "ncomp"    the number of primary components of the localized ideal
--              "ndeg"     degree mX, the number of conjugates of X
--   NOTE:    the 3-step algorithm of seed 001, with step 2 decided by saturation; only the
--            part of I at X, Q = I : (I : mX^infinity)^infinity, is decomposed by
--            primaryDecomposition (the decomposition of the whole ideal can take far longer:
--            docs/backends.md, "Macaulay2").
--   EXAMPLE: R = QQ[x,y]; globalMultiplicity(ideal((x+1)^2+y^2-1, (x-1)^2+y^2-1), ideal(x,y))
--            -- "mult" => 2 (the flat triangle)
globalMultiplicity = (I, mX) -> (
    gdim := dim I;
    ndeg := degree mX;
    (iso, J) := isolatedBySaturation(I, mX);
    if not iso then return hashTable {"gdim" => gdim, "isolated" => false, "mult" => -1,
        "ncomp" => 0, "ndeg" => ndeg};
    Q := saturate(I, J);
    comps := primaryDecomposition Q;
    total := 0;
    isolated := true;
    for q in comps do (
        if isSubset(q, mX) then (
            if dim q > 0 then isolated = false else total = total + degree q;
            );
        );
    if total % ndeg != 0 then error "globalMultiplicity: degree not divisible by degree mX";
    hashTable {"gdim" => gdim, "isolated" => isolated,
        "mult" => if isolated then total // ndeg else -1,
        "ncomp" => #comps, "ndeg" => ndeg}
    )

-- printTagged(H)
--   USAGE:   printTagged(H); H a HashTable with string keys
--   RETURN:  null; prints one line "@@key value" per key, flushed
printTagged = H -> (
    for k in sort keys H do << "@@" << k << " " << toString(H#k) << endl << flush;
    )

-- lowestPower(f, v)
--   USAGE:   lowestPower(f, v); f a polynomial, v one of its variables
--   RETURN:  the largest k such that v^k divides f (the smallest exponent of v among the
--            terms of f); -1 if f = 0
--   EXAMPLE: U = QQ[u0,u1]; lowestPower(u0^3*u1 + u0^4, u0)  -- 3
lowestPower = (f, v) -> (
    if f == 0 then return -1;
    i := index v;
    min apply(exponents f, ex -> ex#i)
    )

-- uResultant(G, U, S, c, seed)
--   USAGE:   uResultant(G, U, S, c, seed); U = K[u0]; S = U[w, y1..ye, Join => false] with w
--            the homogenising variable; G a list of e elements of S, polynomials in y1..ye
--            only, generating an ideal primary to the origin (a complete intersection: e
--            generators in e unknowns); c a list of e integers (the U-coefficients u1..ue
--            of a random line in u-space); seed (an integer) for the change of coordinates
--   RETURN:  a HashTable with keys
--              "zero"     true if the Macaulay U-resultant Res(G^h, u0 w + c1 y1 + ...)
--                         vanishes identically (positive-dimensional zero set of G^h)
--              "exponent" the exponent of u0 (the linear factor of the origin) in that
--                         resultant, or, if it is zero, in the trailing coefficient of
--                         Canny's generalised characteristic polynomial (see NOTE)
--              "route"    "macaulay" or "gcp"
--              "degree"   the degree in u0 of the polynomial the exponent was read from
--              "factors"  its factorization (a string), when K = QQ
--   NOTE:    the U-resultant is prod_j (zeta_j . u)^(q_j) over the zeros zeta_j of G^h in
--            P^e (seed 001 and Macaulay 1916); the origin is zeta = (1, 0, ..., 0), so its
--            multiplicity is the exponent of u0.  On the line u = (u0, c) the resultant is
--            a polynomial in u0 (far cheaper than with e + 1 symbolic u's); another zero
--            with c . zeta = 0 would add to the exponent, so the caller uses two lines.
--            If the resultant vanishes identically, the unknowns are changed by a random
--            invertible integer matrix (seed) and C(s, u0) = Res(u0 w + c.y, g_1^h - s y_1^(d_1),
--            ..., g_e^h - s y_e^(d_e)) is computed (Canny 1990); its lowest non-vanishing
--            coefficient in s vanishes on every isolated zero, and the exponent of u0 there
--            is what this route reads.  The generalised route makes new rings with the same
--            variable names, which rebinds the global symbols w, y1.., u0 and s: build G
--            before calling.
--   EXAMPLE: U = QQ[u0]; S = U[w,y1,Join=>false]; uResultant({y1^2}, U, S, {3}, 1)
--            -- "exponent" => 2
uResultant = (G, U, S, c, seed) -> (
    e := #G;
    w := S_0;
    ys := drop(gens S, 1);
    u0 := U_0;
    Gh := apply(G, g -> homogenize(g, w));
    upoly := sub(u0, S) * w + sum(e, i -> c#i * ys#i);
    r := resultant(prepend(upoly, Gh));
    route := "macaulay";
    f := lift(r, U);
    if r == 0 then (
        route = "gcp";
        setRandomSeed seed;
        A := matrix apply(e, i -> apply(e, j -> random(ZZ, Height => 5)));
        while det A == 0 do A = matrix apply(e, i -> apply(e, j -> random(ZZ, Height => 5)));
        Us := (coefficientRing U)[getSymbol "s", u0];
        Ss := Us[w, ys, Join => false];
        -- S -> Ss: w, y -> w, A y; u0 -> u0 (the variable s is new)
        newY := flatten entries (matrix{drop(gens Ss, 1)} * transpose sub(A, Ss));
        toSs := map(Ss, S, {Ss_0} | newY | {Us_1});
        sv := sub(Us_0, Ss);
        perturbed := apply(e, i -> toSs(Gh#i) - sv * (Ss_(i + 1))^(first degree Gh#i));
        C := lift(resultant(prepend(toSs upoly, perturbed)), Us);
        k := lowestPower(C, Us_0);
        trailing := sum select(terms C, t -> (first exponents t)#0 == k);
        f = (map(U, Us, {1_U, u0})) (trailing // (Us_0)^k);
        );
    fact := try toString factor f else "";
    hashTable {"zero" => (r == 0), "route" => route, "exponent" => lowestPower(f, u0),
        "degree" => (if f == 0 then -1 else first degree f), "factors" => fact}
    )

-- rprLevelIdeal(D, k)
--   USAGE:   rprLevelIdeal(D, k); D a 3 x 4 matrix over QQ, row i = (A_i, B_i, a_i, b_i):
--            base point M_i = (A_i, B_i), platform point m_i = (a_i, b_i) of a 3-RPR design;
--            k >= 1 a level
--   RETURN:  the ideal I_k of the level V_k of the design's shakiness hierarchy, in
--            QQ[q0,q1,q2,q3] (seed 001, '3-RPR manipulator as bar-plate framework'): the rows
--            of G are the gradients of c_1, c_2, c_3 (the leg conditions with r_i = 0; the
--            gradients do not depend on r_i) and of c_4 = q0^2 + q1^2 - 1; I_1 = <det G>;
--            the new generators of level k + 1 are every det G with row j replaced by the
--            gradient of a new generator of level k (j = 1..4), I_(k+1) = I_k + those.
--   NOTE:    written apart from flexion_rpr.lib (Singular), which drops the new generators
--            already in I_k; a generator of I_k has, on V(I_k), a gradient that is a
--            combination of the others', so both give the same varieties.
--   EXAMPLE: I = rprLevelIdeal(matrix(QQ, {{0,0,0,0},{3,0,1,0},{1,3,2,1}}), 1)  -- <s>, degree 4
rprLevelIdeal = (D, k) -> (
    R := QQ[getSymbol "q0", getSymbol "q1", getSymbol "q2", getSymbol "q3"];
    (q0, q1, q2, q3) := toSequence gens R;
    C := apply(3, i -> (
        A := D_(i,0); B := D_(i,1); a := D_(i,2); b := D_(i,3);
        2*A*a*q1^2 - 2*A*a*q0^2 + 4*A*b*q0*q1 - 4*B*a*q0*q1 - 2*B*b*q0^2 + 2*B*b*q1^2
        + (a^2 + b^2)*(q0^2 + q1^2) - 4*A*q0*q3 - 4*A*q1*q2 + 4*B*q0*q2 - 4*B*q1*q3
        + 4*a*q0*q3 - 4*a*q1*q2 - 4*b*q0*q2 - 4*b*q1*q3 + A^2 + B^2 + 4*q2^2 + 4*q3^2))
        | {q0^2 + q1^2 - 1};
    rows := apply(C, c -> flatten entries jacobian matrix {{c}});
    swapped := (f, j) -> (
        g := flatten entries jacobian matrix {{f}};
        det matrix apply(4, i -> if i == j then g else rows#i));
    F := {det matrix rows};
    I := ideal F;
    for lv from 2 to k do (
        F = select(flatten apply(F, f -> apply(4, j -> swapped(f, j))), f -> f != 0);
        I = I + ideal F);
    I
    )

-- sturmCount(f)
--   USAGE:   sturmCount(f); f a nonzero univariate polynomial over QQ
--   RETURN:  the number of distinct real roots of f, by Sturm's theorem: the sign changes of
--            the Sturm sequence f, f', -rem(f, f'), ... at -infinity minus those at
--            +infinity (read from the leading coefficients and degrees)
--   EXAMPLE: R = QQ[x]; sturmCount((x^2 - 2)*(x^2 + 1)*(x - 3))  -- 3
sturmCount = f -> (
    x := (ring f)_0;
    chain := {f, diff(x, f)};
    while last chain != 0 do chain = append(chain, -(chain#-2 % chain#-1));
    chain = drop(chain, -1);
    changes := signs -> #select(#signs - 1, i -> signs#i * signs#(i + 1) < 0);
    lead := apply(chain, p -> leadCoefficient p);
    atMinus := apply(#chain, i -> lead#i * (-1)^(first degree chain#i));
    changes atMinus - changes lead
    )

-- finitePoints(J)
--   USAGE:   finitePoints(J); J an ideal of a polynomial ring over QQ in 2 or 3 variables
--   RETURN:  (d, n, r): d the dimension of V(J) (-1 empty); for d = 0, n its number of
--            distinct points and r the number of real ones (-1: no separating form found);
--            for d <> 0, n = r = -1 (d > 0) or 0 (empty)
--   NOTE:    for a linear form u, the eliminant of u is squarefree of degree degree(J) only
--            if J is radical and u separates its points (degree(J) points counted with
--            multiplicity; a squarefree eliminant of that degree has as many distinct values
--            of u): then every real root is exactly one point, real since its conjugate has
--            the same u.  sturmCount counts the real roots.  Only when that fails is the
--            radical taken (the costly step).  The forms are x0 + (k+2) x1 + (k+3)^2 x2
--            (k = 1, 2, ...), not those of flexion_rpr.lib (Singular tries x1 first), so
--            the two counts share no eliminant.
--   EXAMPLE: S = QQ[x,y]; finitePoints(ideal(x^2 - 2, y - x))  -- (0, 2, 2)
finitePoints = J -> (
    S := ring J;
    m := numgens S;
    d := dim J;
    if d < 0 then return (-1, 0, 0);
    if d > 0 then return (d, -1, -1);
    T := QQ[Variables => m + 1];
    U := QQ[Variables => 1];
    toT := map(T, S, take(gens T, m));
    toU := map(U, T, toList(m:0_U) | {U_0});
    form := k -> sum(m, i -> (k + i + 1)^i * T_i);
    squarefreeEliminant := (JJ, k) -> (
        e := eliminate(take(gens T, m), toT(JJ) + ideal(T_m - form k));
        g := toU(e_0);
        g // gcd(g, diff(U_0, g)));
    len := degree J;
    for k from 1 to 2 do (
        sq := squarefreeEliminant(J, k);
        if first degree sq == len then return (0, len, sturmCount sq));
    rad := radical J;
    n := degree rad;
    for k from 1 to 30 do (
        sq := squarefreeEliminant(rad, k);
        if first degree sq == n then return (0, n, sturmCount sq));
    (0, n, -1)
    )

-- rprFinitePoints(I)
--   USAGE:   rprFinitePoints(I); I a homogeneous ideal in QQ[q0,q1,q2,q3] (rprLevelIdeal)
--   RETURN:  a HashTable: "chart1" => finitePoints of the chart q1 = 1 (the points with
--            q1 <> 0), "chart0" => finitePoints of V(I) with q1 = 0 in the chart q0 = 1; the
--            two cover P^3 minus the line q0 = q1 = 0, which is not a pose
--   EXAMPLE: rprFinitePoints rprLevelIdeal(matrix(QQ, {{0,0,0,0},{3,0,1,0},{1,3,2,1}}), 3)
--            -- chart1 => (0, 32, 10), chart0 => (-1, 0, 0) (seed 001: 32 points, 10 real)
rprFinitePoints = I -> (
    R := ring I;
    S1 := QQ[Variables => 3];
    S0 := QQ[Variables => 2];
    hashTable {"chart1" => finitePoints((map(S1, R, {S1_0, 1_S1, S1_1, S1_2})) I),
               "chart0" => finitePoints((map(S0, R, {1_S0, 0_S0, S0_0, S0_1})) I)}
    )

-- Tests (check "Flexion", run by tests/backends/test_macaulay2_package.py).  Expected values
-- are independent of this code: the flat triangle is 2-rigid (seed 001, Tarnai's Leonardo
-- structure for mu = 1: the primary component <a, b^2>), V(x y, y^2) is the line y = 0, and
-- the U-resultant of the ideal (y1^2) is u0^2 (the origin counted twice), V(x^2 - 2, y - x)
-- is two real points, and the seed's 3-RPR design has V_1 of degree 4, V_2 of degree 18 and
-- 32 points of V_3 off the line q0 = q1 = 0, 10 of them real (seed 001).

TEST ///
R = QQ[x,y]
H = globalMultiplicity(ideal((x+1)^2+y^2-1, (x-1)^2+y^2-1), ideal(x,y))
assert(H#"isolated" and H#"mult" == 2 and H#"ndeg" == 1)
///

TEST ///
R = QQ[x,y]
assert(not first isolatedBySaturation(ideal(x*y, y^2), ideal(x,y)))
H = globalMultiplicity(ideal(x*y, y^2), ideal(x,y))
assert(not H#"isolated" and H#"mult" == -1)
///

TEST ///
U = QQ[u0,u1]
assert(lowestPower(u0^3*u1 + u0^4, u0) == 3)
assert(lowestPower(0_U, u0) == -1)
///

TEST ///
U = QQ[u0]
S = U[w,y1,Join=>false]
H = uResultant({y1^2}, U, S, {3}, 1)
assert(not H#"zero" and H#"exponent" == 2 and H#"route" == "macaulay")
///

TEST ///
R = QQ[x]
assert(sturmCount((x^2 - 2)*(x^2 + 1)*(x - 3)) == 3 and sturmCount(x^2 + 1) == 0)
assert(sturmCount(x^3) == 1 and sturmCount(3_R) == 0)
S = QQ[x,y]
assert(finitePoints(ideal(x^2 - 2, y - x)) == (0, 2, 2))
assert(finitePoints(ideal((x^2 + 1)*(x - 1), y)) == (0, 3, 1))
assert(finitePoints(ideal(x^2, y)) == (0, 1, 1))
assert(finitePoints(ideal(x*y)) == (1, -1, -1))
///

TEST ///
D = matrix(QQ, {{0,0,0,0},{3,0,1,0},{1,3,2,1}})
assert(degree rprLevelIdeal(D, 1) == 4 and degree rprLevelIdeal(D, 2) == 18)
H = rprFinitePoints rprLevelIdeal(D, 3)
-- the seed's 32 points all have q1 <> 0, since the chart q1 = 1 holds 32: none is left for q1 = 0
assert(H#"chart1" == (0, 32, 10) and H#"chart0" == (-1, 0, 0))
///
