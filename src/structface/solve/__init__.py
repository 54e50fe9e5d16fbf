"""The application process of the paper (section 7): UAL initialisation and resolution."""
