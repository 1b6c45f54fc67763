-- flexion.m2: flexion order of a configuration X, the Macaulay2 side of the pipeline.
--
-- Seed 001 (Nawratil 2024, "Redefinition of higher-order flexibility"): if X does not
-- belong to a continuous flexion, its flexion order is the number of coinciding
-- realizations at X (the multiplicity of X in V(I)) minus 1; otherwise it is infinity.
--
-- The Python pipeline writes a small driver that defines the ring, the ideal I of the
-- constraint system and the maximal ideal mX of X (generated variable names a, z1, z2 ...;
-- over a number field the variable a and its minimal polynomial are part of I and mX),
-- then loads this file and calls globalMultiplicity.  No string from a user's file is
-- ever part of a script.  Results are printed as lines "@@key value", with flush, since
-- buffered output is lost when the process is killed at the time limit.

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
--            DESIGN.md section 3).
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
