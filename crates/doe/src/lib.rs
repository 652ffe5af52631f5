//! Designs of experiments: factorials, Plackett-Burman, Box-Behnken, CCD, LHS (grows in issue 4).
