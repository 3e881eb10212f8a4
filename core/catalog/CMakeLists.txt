# module catalog
