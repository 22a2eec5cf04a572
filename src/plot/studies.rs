//! Figures of the 2D studies (issue 5), rebuilt from the shipped data in `data/dem2d/`.
