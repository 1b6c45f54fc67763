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

export {"isolatedBySaturation", "globalMultiplicity", "printTagged", "lowestPower", "uResultant"}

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

-- Tests (check "Flexion", run by tests/backends/test_macaulay2_package.py).  Expected values
-- are independent of this code: the flat triangle is 2-rigid (seed 001, Tarnai's Leonardo
-- structure for mu = 1: the primary component <a, b^2>), V(x y, y^2) is the line y = 0, and
-- the U-resultant of the ideal (y1^2) is u0^2 (the origin counted twice).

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
