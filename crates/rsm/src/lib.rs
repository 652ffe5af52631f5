//! Response surfaces: least squares, ANOVA, model reduction (grows in issue 4).
