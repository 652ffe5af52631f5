//! Virtual tests: lateral-wall collapse, soil-bin furrow, direct shear (grows in issue 5).
